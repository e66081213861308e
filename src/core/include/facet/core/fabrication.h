#pragma once
// The fabrication conditions of a result (what must hold for it to be built), as every command
// reports them: one entry per condition with its count of failing elements, the first of those
// elements by id, and whether the user accepted the defect knowingly (`--allow-...`). Filled by
// each module's verification code, which is independent of the code that made the result.
#include <string>
#include <vector>

#include "facet/core/report.h"

namespace facet {

struct FabricationCondition {
  std::string name;          ///< e.g. "simple_faces", "no_self_intersections"
  std::string description;   ///< one line: what holds when the condition passes
  std::string element_kind;  ///< what `elements` index: "face", "face_pair", "node_pair", ...
  long count = 0;            ///< failing elements (0: the condition holds)
  int stride = 1;            ///< ids per element in `elements` (2 for pairs)
  bool allowed = false;      ///< the user accepted this defect (`--allow-...`)
  /// The first failing elements (ids as written to the output; pairs as two consecutive ids).
  std::vector<long> elements;
  bool pass() const { return count == 0; }
};

struct FabricationReport {
  std::vector<FabricationCondition> conditions;
  /// Adds a condition from its failing elements (at most `max_listed` are kept; `count` is the
  /// full number). `stride` is 2 for pairs.
  static constexpr std::size_t kListed = 100;
  FabricationCondition& add(std::string name, std::string description, std::string element_kind,
                            const std::vector<long>& failing, int stride = 1,
                            std::size_t max_listed = kListed);
  /// Keeps at most `max_listed` elements per condition (the counts stay).
  void limit_listed(std::size_t max_listed = kListed);
  /// Every condition holds or was allowed.
  bool buildable() const;
  /// Conditions that fail and were not allowed.
  std::vector<const FabricationCondition*> blocking() const;
  /// "2 conditions fail: simple_faces (3 faces: 12, 40, 77), ..." for error messages; "" if none.
  std::string summary() const;
  /// {"buildable": bool, "conditions": [{"name", "description", "element_kind", "count", "pass",
  /// "allowed", "elements"}...]}
  json to_json() const;
};

}  // namespace facet
