#include <sys/mman.h>
#include <sys/resource.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
int main(int argc, char** argv) {
  size_t mb = atoi(argv[1]); bool huge = argc > 2 && argv[2][0] == 'h';
  size_t n = mb << 20;
  for (int rep = 0; rep < 3; ++rep) {
    char* p = (char*)aligned_alloc(2 << 20, n);
    if (huge) madvise(p, n, MADV_HUGEPAGE);
    rusage a, b; getrusage(RUSAGE_SELF, &a);
    auto t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < n; i += 4096) p[i] = 1;
    auto t1 = std::chrono::steady_clock::now();
    getrusage(RUSAGE_SELF, &b);
    double sys = (b.ru_stime.tv_sec - a.ru_stime.tv_sec) + 1e-6 * (b.ru_stime.tv_usec - a.ru_stime.tv_usec);
    printf("%zu MB %s: wall %.3f s sys %.3f s -> %.2f GB/s by sys, faults %ld\n", mb, huge ? "huge" : "4k",
           std::chrono::duration<double>(t1 - t0).count(), sys, mb / 1024.0 / sys, b.ru_minflt - a.ru_minflt);
    free(p);
  }
}
