#pragma once
// The REST API v1: the route table (routes.cpp) over the campaign services.
#include "backends/registry.hpp"
#include "campaign/services.hpp"
#include "http/limits.hpp"
#include "http/router.hpp"

namespace prefpush::http {

struct ApiInfo {
  bool tls = false;
  PerExpertCaps* streams = nullptr;        // open event streams per expert
  PerExpertCaps* bo_runs = nullptr;        // analysis:bo runs going at once
  PerExpertCaps* analysis_runs = nullptr;  // analyses (GET .../analysis) going at once
};

void install_routes(Router& router, campaign::Services& services,
                    const backends::Registry& backends, ApiInfo info);

}  // namespace prefpush::http
