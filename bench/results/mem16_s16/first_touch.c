#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
static double now(){struct timespec t;clock_gettime(CLOCK_MONOTONIC,&t);return t.tv_sec+t.tv_nsec*1e-9;}
int main(int argc,char**argv){
  size_t mb=atoi(argv[1]); size_t n=mb<<20; int huge=atoi(argv[2]);
  for(int r=0;r<3;++r){
    char*p=mmap(0,n+(2<<20),PROT_READ|PROT_WRITE,MAP_PRIVATE|MAP_ANONYMOUS,-1,0);
    char*q=(char*)(((size_t)p+(2<<20)-1)&~((size_t)(2<<20)-1));
    if(huge) madvise(q,n,MADV_HUGEPAGE);
    double t0=now(); for(size_t i=0;i<n;i+=4096) q[i]=1; double t1=now();
    printf("round %d: %zu MB %s first touch %.1f ms (%.2f ms/MB)\n",r,mb,huge?"THP":"4K",(t1-t0)*1e3,(t1-t0)*1e3/mb);
    munmap(p,n+(2<<20));
  }
}
