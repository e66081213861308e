#pragma once
// The unit cube of b0 struts with its six outward-oriented b0 squares: a closed oriented
// 2-manifold Zome model, shared by the model and panel-code tests.
#include <cstdint>

#include "facet/zome/model.h"

namespace facet::zome::test {

inline ZVec P(std::int64_t x, std::int64_t y, std::int64_t z) {
  return ZVec(ZNumber::integer(x), ZNumber::integer(y), ZNumber::integer(z));
}

inline ZomeModel unit_cube() {
  ZomeModel m;
  for (int i = 0; i < 8; ++i) m.add_node(P(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  const int e[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                        {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (auto& s : e) m.add_strut(s[0], s[1]);
  m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return m;
}

}  // namespace facet::zome::test
