#pragma once
// The setup's large arrays (a copy of the matrix, the strong-coupling mask, the coarse matrices,
// the float copies) are new memory every time, and first touching it costs a page fault per 4 KB
// page. On the virtual machines this project is measured on that was 1.1 s for 160 MB, more than
// the rest of the 10^6 setup together (docs/solver.md, "Setup profile"). These helpers give such
// arrays transparent huge pages where the kernel allows it on request (THP "madvise" mode, the
// default of many distributions): 512 times fewer faults. Small arrays, other systems: a plain
// allocation.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace pamg::detail {

// Below this size an array gains little from huge pages (and may share them with others). 4 MB,
// as detail::huge_page_alloc: with 8 MB the 10^6-row arrays of doubles (8 000 008 bytes, 1/a_ii,
// the pairing's and the colouring's arrays) fell just below it and took ~1950 faults each.
inline constexpr std::size_t kLargeArrayBytes = std::size_t{4} << 20;

// A std::vector's data start just past a page boundary, not on a 2 MB one: the partial huge
// pages at its head and tail (up to 511 4 KB pages each) cannot be huge pages. Instead of a
// fault per 4 KB page on first touch (12-20 us each on these VMs), they are populated by one
// madvise(MADV_POPULATE_WRITE) call each (Linux 5.14; ~1.5 us a page measured; an older kernel
// refuses the advice and the pages fault as before).
inline void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes < kLargeArrayBytes) return;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20, page = 4096;
  const auto start = reinterpret_cast<std::uintptr_t>(p), end = start + bytes;
  const std::uintptr_t b = (start + huge - 1) & ~(huge - 1), e = end & ~(huge - 1);
  // Advice only: a kernel without THP refuses it and the array gets ordinary pages.
  if (e > b) (void)madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#if defined(MADV_POPULATE_WRITE)
  const std::uintptr_t head = start & ~(page - 1), tail = (end + page - 1) & ~(page - 1);
  if (e > b) {
    if (b > head) (void)madvise(reinterpret_cast<void*>(head), b - head, MADV_POPULATE_WRITE);
    if (tail > e) (void)madvise(reinterpret_cast<void*>(e), tail - e, MADV_POPULATE_WRITE);
  }
#endif
#else
  (void)p;
  (void)bytes;
#endif
}

// v becomes n copies of value, in fresh memory advised before it is touched (when it must grow).
template <class T>
void assign_large(std::vector<T>& v, std::size_t n, const T& value = T{}) {
  if (v.capacity() < n) {
    std::vector<T> fresh;
    fresh.reserve(n);
    advise_huge_pages(fresh.data(), n * sizeof(T));
    v.swap(fresh);
  }
  v.assign(n, value);
}

// v becomes a copy of s (as assign_large).
template <class T>
void copy_large(std::vector<T>& v, std::span<const T> s) {
  if (v.capacity() < s.size()) {
    std::vector<T> fresh;
    fresh.reserve(s.size());
    advise_huge_pages(fresh.data(), s.size() * sizeof(T));
    v.swap(fresh);
  }
  v.assign(s.begin(), s.end());
}

// Capacity for n elements (push_back afterwards), advised as above; the contents are dropped.
template <class T>
void reserve_large(std::vector<T>& v, std::size_t n) {
  v.clear();
  if (v.capacity() < n) {
    std::vector<T> fresh;
    fresh.reserve(n);
    advise_huge_pages(fresh.data(), n * sizeof(T));
    v.swap(fresh);
  }
}

// v of size n with its contents undefined: to be overwritten (advised as above when it grows).
template <class T>
void resize_large(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) reserve_large(v, n);
  v.resize(n);
}

// A vector of n copies of value in advised memory.
template <class T>
std::vector<T> large_vector(std::size_t n, const T& value = T{}) {
  std::vector<T> v;
  assign_large(v, n, value);
  return v;
}

}  // namespace pamg::detail
