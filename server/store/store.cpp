#include "store/store.hpp"

#include "store/migrations.hpp"

namespace prefpush::store {

Store::Store(const std::string& path)
    : db_(path), repo_(db_), read_db_(path), read_repo_(read_db_), group_(db_, mutex_) {
  migrate(db_);
}

}  // namespace prefpush::store
