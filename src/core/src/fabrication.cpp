#include "facet/core/fabrication.h"

#include <algorithm>
#include <sstream>

namespace facet {

FabricationCondition& FabricationReport::add(std::string name, std::string description,
                                             std::string element_kind,
                                             const std::vector<long>& failing, int stride,
                                             std::size_t max_listed) {
  FabricationCondition c;
  c.name = std::move(name);
  c.description = std::move(description);
  c.element_kind = std::move(element_kind);
  c.stride = stride > 0 ? stride : 1;
  c.count = static_cast<long>(failing.size() / static_cast<std::size_t>(c.stride));
  const std::size_t keep = std::min(failing.size(), max_listed * static_cast<std::size_t>(c.stride));
  c.elements.assign(failing.begin(), failing.begin() + static_cast<std::ptrdiff_t>(keep));
  conditions.push_back(std::move(c));
  return conditions.back();
}

void FabricationReport::limit_listed(std::size_t max_listed) {
  for (auto& c : conditions) {
    const std::size_t keep = max_listed * static_cast<std::size_t>(c.stride);
    if (c.elements.size() > keep) c.elements.resize(keep);
  }
}

bool FabricationReport::buildable() const { return blocking().empty(); }

std::vector<const FabricationCondition*> FabricationReport::blocking() const {
  std::vector<const FabricationCondition*> out;
  for (const auto& c : conditions)
    if (!c.pass() && !c.allowed) out.push_back(&c);
  return out;
}

std::string FabricationReport::summary() const {
  const auto b = blocking();
  if (b.empty()) return "";
  std::ostringstream s;
  s << b.size() << (b.size() == 1 ? " fabrication condition fails: " : " fabrication conditions fail: ");
  for (std::size_t i = 0; i < b.size(); ++i) {
    const FabricationCondition& c = *b[i];
    if (i) s << "; ";
    s << c.name << " (" << c.count << ' ' << c.element_kind << (c.count == 1 ? "" : "s");
    const std::size_t shown = std::min<std::size_t>(c.elements.size(), 6);
    for (std::size_t k = 0; k < shown; ++k) s << (k ? ", " : ": ") << c.elements[k];
    if (c.elements.size() > shown || static_cast<long>(c.elements.size()) < c.count) s << ", ...";
    s << ')';
  }
  return s.str();
}

json FabricationReport::to_json() const {
  json list = json::array();
  for (const auto& c : conditions)
    list.push_back({{"name", c.name},
                    {"description", c.description},
                    {"element_kind", c.element_kind},
                    {"count", c.count},
                    {"pass", c.pass()},
                    {"allowed", c.allowed},
                    {"elements", c.elements}});
  return {{"buildable", buildable()}, {"conditions", list}};
}

}  // namespace facet
