#include <immintrin.h>
#include <chrono>
#include <cstdio>
#include <random>
alignas(64) double A[4096]; alignas(64) float F[4096]; alignas(64) long long J[4096]; alignas(64) int J32[4096];
int main() {
  std::mt19937 r(1);
  for (int i=0;i<4096;++i){A[i]=i*0.5;F[i]=i;J[i]=(i + (r()%64)) & 4095; J32[i]=int(J[i]);}
  const int reps=20000; volatile double sink;
  const char* nm[6]={"zmm f64 hw gather","zmm f64 manual","zmm f32 hw gather (16)","zmm f32 manual (16)","ymm f32 hw gather (8)","ymm f32 manual (8)"};
  for (int which=0; which<6; ++which) { double best=1e9;
   for (int t=0;t<7;++t){
    auto t0=std::chrono::steady_clock::now();
    __m512d acc[8]; for(auto&a:acc)a=_mm512_setzero_pd();
    __m512 accf[8]; for(auto&a:accf)a=_mm512_setzero_ps();
    for (int rr=0;rr<reps;++rr) for (int i=0;i<4096-256;i+=128)
     #pragma GCC unroll 8
     for(int k=0;k<8;++k){
      const long long* j=J+i+8*k; const int* q=J32+i+16*k;
      if (which==0){ acc[k]=_mm512_add_pd(acc[k],_mm512_i64gather_pd(_mm512_load_si512(j),A,8)); }
      else if (which==1){ acc[k]=_mm512_add_pd(acc[k],_mm512_set_pd(A[j[7]],A[j[6]],A[j[5]],A[j[4]],A[j[3]],A[j[2]],A[j[1]],A[j[0]])); }
      else if (which==2){ accf[k]=_mm512_add_ps(accf[k],_mm512_i32gather_ps(_mm512_load_si512(q),F,4)); }
      else if (which==3){ accf[k]=_mm512_add_ps(accf[k],_mm512_set_ps(F[q[15]],F[q[14]],F[q[13]],F[q[12]],F[q[11]],F[q[10]],F[q[9]],F[q[8]],F[q[7]],F[q[6]],F[q[5]],F[q[4]],F[q[3]],F[q[2]],F[q[1]],F[q[0]])); }
      else if (which==4){ __m256 g=_mm256_i32gather_ps(F,_mm256_load_si256((const __m256i*)q),4); accf[k]=_mm512_add_ps(accf[k],_mm512_castps256_ps512(g)); }
      else { __m256 g=_mm256_set_ps(F[q[7]],F[q[6]],F[q[5]],F[q[4]],F[q[3]],F[q[2]],F[q[1]],F[q[0]]); accf[k]=_mm512_add_ps(accf[k],_mm512_castps256_ps512(g)); }
    }
    double s=0; for(int k=0;k<8;++k){ s+=_mm512_reduce_add_pd(acc[k]); s+=_mm512_reduce_add_ps(accf[k]);} sink=s;
    double sec=std::chrono::duration<double>(std::chrono::steady_clock::now()-t0).count();
    double per=sec/(double(reps)*((4096-256)/128)*8); if(per<best)best=per; }
   std::printf("%-26s %.3f ns\n",nm[which],best*1e9); }
}
