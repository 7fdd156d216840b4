// SPDX-License-Identifier: MIT
// Large output arrays on transparent huge pages: first-touch page faults are a large share of
// a big mesh's time on a virtual machine, and 2 MB pages cut their number by 512.
// Private to the mesh layer.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace frep::mesh::detail {

// Asks the kernel to back the whole 2 MB pages inside [p, p + bytes) with transparent huge
// pages. The output arrays are written once, front to back: with 4 KB pages their first-touch
// faults cost a third of a large run on a virtual machine.
inline void advise_huge_pages(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kPage = std::uintptr_t(2) << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (begin + kPage - 1) & ~(kPage - 1), hi = (begin + bytes) & ~(kPage - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

// Reserves room for `more` elements past the size of `v`; a new block is asked for huge pages
// before anything touches it. Growth at least doubles, so appends stay amortised O(1).
template <class T>
void make_room(std::vector<T>& v, std::size_t more) {
  if (v.capacity() - v.size() >= more) return;
  std::vector<T> bigger;
  bigger.reserve(std::max(2 * v.capacity(), v.size() + more));
  advise_huge_pages(bigger.data(), bigger.capacity() * sizeof(T));
  bigger.insert(bigger.end(), v.begin(), v.end());
  v.swap(bigger);
}

}  // namespace frep::mesh::detail
