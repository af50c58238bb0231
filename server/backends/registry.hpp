#pragma once
// The backends a server offers, by name. Built once at start (app.cpp) and read-only after.
#include <memory>
#include <string>
#include <vector>

#include "backends/backend_entry.hpp"

namespace prefpush::backends {

class Registry {
 public:
  void add(std::unique_ptr<BackendEntry> entry);
  // nullptr for a name the registry does not hold.
  BackendEntry* find(const std::string& name) const;
  std::vector<std::string> names() const;
  // BackendEntry::shutdown() of every entry (the server is stopping).
  void shutdown() const;

 private:
  std::vector<std::unique_ptr<BackendEntry>> entries_;
};

// The registry of a normal server: "sim" (the simulator), "none" (the client evaluates), and
// `robot` when the server was given a rig ("robot": robot_backend_entry.hpp).
Registry default_registry(std::unique_ptr<BackendEntry> robot = nullptr);

}  // namespace prefpush::backends
