#pragma once
// HeapWorkspace: glibc's allocator keeps large freed blocks on the heap inside a solve (an
// engine internal of src/vtpi, used around Ipopt's and the Newton path's iterations).
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <limits>

namespace facet::vtpi::detail {

/// Solvers that allocate their factor workspace afresh for every factorization (MUMPS through
/// Ipopt's interface; CHOLMOD's supernodal numeric factorization, its update workspace) and the
/// Newton path's O(nnz) vectors: blocks above glibc's largest mmap threshold (32 MB) are
/// mmap-ed, so every factorization page-faults its whole workspace in again (an elk.off dual
/// solve with E_fair, 3290 triangles: 12 million minor faults, a fifth of its CPU time in the
/// kernel). Inside this guard glibc serves them from the heap and keeps the freed memory (no
/// mmap, no trimming); afterwards glibc's defaults come back (freed memory is trimmed on the
/// next free). Nested guards keep the outermost one's scope.
class HeapWorkspace {
 public:
#if defined(__GLIBC__)
  HeapWorkspace() {
    if (depth_++ == 0) mallopt(M_MMAP_MAX, 0), mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  }
  ~HeapWorkspace() {
    if (--depth_ == 0) mallopt(M_MMAP_MAX, kDefaultMmapMax), mallopt(M_TRIM_THRESHOLD, kDefaultTrim);
  }
#endif
  HeapWorkspace(const HeapWorkspace&) = delete;
  HeapWorkspace& operator=(const HeapWorkspace&) = delete;

 private:
  static constexpr int kDefaultMmapMax = 65536, kDefaultTrim = 128 * 1024;  // glibc's defaults
  static inline thread_local int depth_ = 0;
};

}  // namespace facet::vtpi::detail
