#pragma once
// The static web folder (issue 9, item 12). Only regular files whose resolved path (symlinks
// followed) lies inside the folder are served, and no path with a NUL, a backslash, a control
// character or a "." / ".." segment. Bodies go out as sized content, which httplib never
// compresses on the fly (it would Brotli-compress a 1 MB module at quality 11 on every request);
// text types are gzipped once and served as such to clients that accept gzip. Every answer has
// an ETag (a hash of the content) and "Cache-Control: no-cache", so a browser revalidates and
// gets 304 while the file is unchanged.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace prefpush::http {

class StaticFiles {
 public:
  // Throws std::runtime_error if root is not a directory.
  explicit StaticFiles(const std::string& root);
  // Answers a GET or HEAD of req.path; false when no such file may be served (the caller's 404).
  bool serve(const httplib::Request& req, httplib::Response& res);

 private:
  struct File;
  std::shared_ptr<const File> load(const std::filesystem::path& resolved);

  std::filesystem::path root_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const File>> cache_;
};

}  // namespace prefpush::http
