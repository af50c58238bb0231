#include "http/static_files.hpp"

#include <httplib.h>
#include <sys/stat.h>
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace prefpush::http {
namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxFileBytes = 64u << 20;

struct Type {
  const char* ext;
  const char* mime;
  bool compressible;
};
constexpr Type kTypes[] = {
    {".html", "text/html; charset=utf-8", true},
    {".htm", "text/html; charset=utf-8", true},
    {".js", "text/javascript; charset=utf-8", true},
    {".mjs", "text/javascript; charset=utf-8", true},
    {".css", "text/css; charset=utf-8", true},
    {".json", "application/json", true},
    {".map", "application/json", true},
    {".svg", "image/svg+xml", true},
    {".txt", "text/plain; charset=utf-8", true},
    {".wasm", "application/wasm", true},
    {".png", "image/png", false},
    {".jpg", "image/jpeg", false},
    {".jpeg", "image/jpeg", false},
    {".gif", "image/gif", false},
    {".webp", "image/webp", false},
    {".ico", "image/x-icon", false},
    {".woff2", "font/woff2", false},
    {".woff", "font/woff", false},
};

const Type& type_of(const fs::path& p) {
  static const Type other{"", "application/octet-stream", false};
  const std::string ext = p.extension().string();
  for (const Type& t : kTypes)
    if (ext == t.ext) return t;
  return other;
}

std::string gzip(const std::string& in) {
  z_stream z{};
  if (deflateInit2(&z, 9, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) return "";
  std::string out(deflateBound(&z, static_cast<uLong>(in.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return rc == Z_STREAM_END ? out : "";
}

// FNV-1a: a content hash for the ETag, the same in every run.
std::string etag_of(const std::string& body) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : body) h = (h ^ c) * 1099511628211ull;
  char buf[40];
  std::snprintf(buf, sizeof buf, "\"%016llx-%zx\"", static_cast<unsigned long long>(h),
                body.size());
  return buf;
}

bool accepts_gzip(const std::string& accept_encoding) {
  std::stringstream ss(accept_encoding);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b);
    if (item.rfind("gzip", 0) != 0) continue;
    const auto q = item.find("q=");
    return q == std::string::npos || std::atof(item.c_str() + q + 2) > 0;
  }
  return false;
}

bool matches_etag(const std::string& if_none_match, const std::string& etag) {
  std::stringstream ss(if_none_match);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b, e - b + 1);
    if (item.rfind("W/", 0) == 0) item = item.substr(2);
    if (item == "*" || item == etag) return true;
  }
  return false;
}

// The path below the root that a URL path names, or "" when it may name nothing.
std::string relative_path(const std::string& url_path) {
  if (url_path.empty() || url_path[0] != '/') return "";
  for (unsigned char c : url_path)
    if (c < 0x20 || c == 0x7f || c == '\\') return "";
  std::string rel;
  std::size_t start = 1;
  while (start <= url_path.size()) {
    auto slash = url_path.find('/', start);
    if (slash == std::string::npos) slash = url_path.size();
    const std::string seg = url_path.substr(start, slash - start);
    if (seg == "." || seg == "..") return "";
    if (!seg.empty()) rel += (rel.empty() ? "" : "/") + seg;
    start = slash + 1;
  }
  if (url_path.back() == '/') rel += (rel.empty() ? "" : "/") + std::string("index.html");
  return rel;
}

// Whether p lies inside root (both canonical).
bool inside(const fs::path& p, const fs::path& root) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *q != *r) return false;
  return true;
}

}  // namespace

struct StaticFiles::File {
  std::int64_t mtime_ns = 0;
  std::uintmax_t size = 0;
  std::string body, gzipped, etag;
  const Type* type = nullptr;
};

StaticFiles::StaticFiles(const std::string& root) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec || !fs::is_directory(root_))
    throw std::runtime_error("--web: '" + root + "' is not a directory");
}

std::shared_ptr<const StaticFiles::File> StaticFiles::load(const fs::path& resolved) {
  struct stat st {};
  if (::stat(resolved.c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
      static_cast<std::uintmax_t>(st.st_size) > kMaxFileBytes)
    return nullptr;
  const std::int64_t mtime = std::int64_t{st.st_mtim.tv_sec} * 1000000000 + st.st_mtim.tv_nsec;
  const std::string key = resolved.string();
  {
    std::lock_guard lock(mutex_);
    auto it = cache_.find(key);
    if (it != cache_.end() && it->second->mtime_ns == mtime &&
        it->second->size == static_cast<std::uintmax_t>(st.st_size))
      return it->second;
  }
  auto f = std::make_shared<File>();
  std::ifstream in(resolved, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) return nullptr;
  f->body = text.str();
  f->mtime_ns = mtime;
  f->size = static_cast<std::uintmax_t>(st.st_size);
  f->type = &type_of(resolved);
  f->etag = etag_of(f->body);
  if (f->type->compressible && f->body.size() >= 256) {
    std::string z = gzip(f->body);
    if (!z.empty() && z.size() < f->body.size()) f->gzipped = std::move(z);
  }
  std::lock_guard lock(mutex_);
  cache_[key] = f;
  return f;
}

bool StaticFiles::serve(const httplib::Request& req, httplib::Response& res) {
  const std::string rel = relative_path(req.path);
  if (rel.empty()) return false;
  std::error_code ec;
  const fs::path resolved = fs::canonical(root_ / rel, ec);
  if (ec || !inside(resolved, root_)) return false;
  const auto file = load(resolved);
  if (!file) return false;
  res.set_header("ETag", file->etag);
  res.set_header("Cache-Control", "no-cache");
  if (file->type->compressible) res.set_header("Vary", "Accept-Encoding");
  if (matches_etag(req.get_header_value("If-None-Match"), file->etag)) {
    res.status = 304;
    return true;
  }
  const bool gz = !file->gzipped.empty() && accepts_gzip(req.get_header_value("Accept-Encoding"));
  if (gz) res.set_header("Content-Encoding", "gzip");
  const std::string* body = gz ? &file->gzipped : &file->body;
  res.status = 200;
  if (body->empty()) {
    res.set_content("", file->type->mime);
    return true;
  }
  // A sized content provider: httplib sends it as it is (no compression on the fly).
  res.set_content_provider(
      body->size(), file->type->mime,
      [file, body](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
        return sink.write(body->data() + offset, length);
      });
  return true;
}

}  // namespace prefpush::http
