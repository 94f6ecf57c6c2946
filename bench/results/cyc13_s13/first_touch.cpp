#include <sys/mman.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <chrono>
double cpu() { timespec t; clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main() {
  const size_t bytes = 52u << 20;
  for (int huge = 0; huge < 2; ++huge) for (int r = 0; r < 3; ++r) {
    double c0 = cpu(); auto w0 = std::chrono::steady_clock::now();
    void* p = std::aligned_alloc(2 << 20, bytes);
    if (huge) madvise(p, bytes, MADV_HUGEPAGE);
    std::memset(p, 0, bytes);
    double c1 = cpu(); auto w1 = std::chrono::steady_clock::now();
    std::memset(p, 1, bytes);
    double c2 = cpu();
    std::printf("huge %d: first touch %.1f ms cpu (%.1f wall), rewrite %.1f ms cpu\n", huge, 1e3*(c1-c0), std::chrono::duration<double,std::milli>(w1-w0).count(), 1e3*(c2-c1));
    std::free(p);
  }
}
