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

 private:
  std::vector<std::unique_ptr<BackendEntry>> entries_;
};

// The registry of a normal server: "sim" (the simulator) and "none" (the client evaluates).
Registry default_registry();

}  // namespace prefpush::backends
