#include "pusher/params.hpp"
