#include "backends/registry.hpp"

#include <stdexcept>

#include "backend/sim_backend.hpp"
#include "backends/none_backend.hpp"
#include "backends/sim_backend_entry.hpp"

namespace prefpush::backends {

void Registry::add(std::unique_ptr<BackendEntry> entry) {
  if (find(entry->name())) throw std::logic_error("backend '" + entry->name() + "' twice");
  entries_.push_back(std::move(entry));
}

BackendEntry* Registry::find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e->name() == name) return e.get();
  return nullptr;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e->name());
  return out;
}

void Registry::shutdown() const {
  for (const auto& e : entries_) e->shutdown();
}

Registry default_registry(std::unique_ptr<BackendEntry> robot) {
  Registry r;
  r.add(std::make_unique<SimBackendEntry>(std::make_unique<hw::SimBackend>()));
  r.add(std::make_unique<NoneBackend>());
  if (robot) r.add(std::move(robot));
  return r;
}

}  // namespace prefpush::backends
