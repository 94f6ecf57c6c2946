#pragma once
// Vectors in transparent huge pages. First touching fresh memory costs a page fault per 4 kB
// page, about 12-25 us on this project's virtual machines: nine 8 MB vectors (one BiCGSTAB solve
// at 10^6 rows) took 0.43-0.49 s to allocate and zero, against 0.023 s in 2 MB pages (and 0.06 s
// to rewrite them). Arrays of 4 MB and more are aligned to 2 MB and advised as huge pages
// (Linux, THP "madvise" or "always"); smaller ones are plain allocations.
#include <cstddef>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace pamg::detail {

void* huge_page_alloc(std::size_t bytes);
void huge_page_free(void* p) noexcept;

// Growth without a value is default-initialisation: HugeVector<double> v(n) and v.resize(n)
// leave the new numbers undefined (a std::vector would zero them). Every such growth here is
// written in full before it is read (session 14's audit: restricted_upper's col/val/val32, the
// first sweep's ranges, galerkin_values' upper parts, the coarse right-hand side, train()'s
// vectors). The zero fill was a pass that the real write repeats: in a process's first setup
// the first touch of the pages, in later ones 5-6 ms of memset at 10^6 rows (perf).
// Give a value for a filled array: v.resize(n, 0.0), v.assign(n, 0), HugeVector<T>(n, T{}).
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(huge_page_alloc(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { huge_page_free(p); }
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    std::construct_at(p, std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

// An array of n T in huge pages (as HugeVector) that is NOT initialised: for arrays that are
// written before they are read (work vectors, outputs), where a HugeVector's value-initialisation
// is a pass over memory that the first real write repeats. T must be trivially copyable.
template <class T>
class HugeBuffer {
 public:
  HugeBuffer() = default;
  explicit HugeBuffer(std::size_t n)
      : p_(n > 0 ? static_cast<T*>(huge_page_alloc(n * sizeof(T))) : nullptr), n_(n) {}
  HugeBuffer(HugeBuffer&& o) noexcept : p_(o.p_), n_(o.n_) { o.p_ = nullptr, o.n_ = 0; }
  HugeBuffer& operator=(HugeBuffer&& o) noexcept {
    if (this != &o) {
      huge_page_free(p_);
      p_ = o.p_, n_ = o.n_;
      o.p_ = nullptr, o.n_ = 0;
    }
    return *this;
  }
  ~HugeBuffer() { huge_page_free(p_); }
  T* data() const noexcept { return p_; }
  std::size_t size() const noexcept { return n_; }
  T& operator[](std::size_t i) const noexcept { return p_[i]; }
  std::span<T> span() const noexcept { return {p_, n_}; }
  T* begin() const noexcept { return p_; }
  T* end() const noexcept { return p_ + n_; }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0;
};

}  // namespace pamg::detail
