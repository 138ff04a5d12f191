#include <immintrin.h>
#include <chrono>
#include <cstdio>
#include <random>
alignas(64) double X[2048], Y[2048];
int main() {
  std::mt19937 r(1); std::uniform_real_distribution<double> u(0.5, 20);
  for (int i=0;i<2048;++i){X[i]=u(r);Y[i]=u(r);}
  const int reps = 20000;
  double best[4]={1e9,1e9,1e9,1e9}; volatile double sink;
  for (int t=0;t<5;++t) for (int which=0; which<4; ++which) {
    auto t0 = std::chrono::steady_clock::now();
    __m512d acc[8]; for(auto&a:acc)a=_mm512_setzero_pd();
    __m256d acy[8]; for(auto&a:acy)a=_mm256_setzero_pd();
    for (int rr=0; rr<reps; ++rr)
      for (int i=0;i<2048;i+=64) {
        for (int k=0;k<8;++k) {
          __m512d x=_mm512_load_pd(X+i+8*k), y=_mm512_load_pd(Y+i+8*k);
          if (which==0) acc[k]=_mm512_add_pd(acc[k],_mm512_div_pd(x,y));
          else if (which==1) acc[k]=_mm512_add_pd(acc[k],_mm512_sqrt_pd(x));
          else if (which==2) { __m256d a=_mm256_load_pd(X+i+4*k), b=_mm256_load_pd(Y+i+4*k); acy[k]=_mm256_add_pd(acy[k],_mm256_div_pd(a,b)); }
          else { __m256d a=_mm256_load_pd(X+i+4*k); acy[k]=_mm256_add_pd(acy[k],_mm256_sqrt_pd(a)); }
        }
      }
    double s=0; for(int k=0;k<8;++k){s+=_mm512_reduce_add_pd(acc[k]); s+=acy[k][0];} sink=s;
    double sec = std::chrono::duration<double>(std::chrono::steady_clock::now()-t0).count();
    double per = sec / (double(reps)*2048/64*8);
    if (per<best[which]) best[which]=per;
  }
  const char* nm[4]={"vdivpd zmm","vsqrtpd zmm","vdivpd ymm","vsqrtpd ymm"};
  for(int k=0;k<4;++k) std::printf("%-12s %.3f ns/instr = %.2f cyc@2.1GHz\n",nm[k],best[k]*1e9,best[k]*2.1e9);
}
