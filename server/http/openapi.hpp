#pragma once
// The OpenAPI 3 document of the REST API v1 (http/openapi.json, embedded at build time).
#include <string>

namespace prefpush::http {

const std::string& openapi_document();

}  // namespace prefpush::http
