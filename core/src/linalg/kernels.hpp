#pragma once
// One kernel: plain functions on column-major arrays, so that a kernel compiled for another
// instruction set shares no type or inline function with the rest of the program (its Eigen is
// renamed, see avx2/spd_avx2.cpp). n x n matrices; `vectors` may be null for eigenvalues only.
namespace sabci::linalg {

struct Kernel {
  const char* name;
  void (*eigen)(long n, const double* a, double* values, double* vectors);
  void (*from_eigen)(long n, const double* u, const double* d, double* out);  // U diag(d) Uᵀ
  void (*congruence)(long n, const double* w, const double* c, double* out);  // W C W
  void (*in_basis)(long n, const double* u, const double* x, double* out);    // Uᵀ X U
  void (*from_basis)(long n, const double* u, const double* x, double* out);  // U X Uᵀ
  void (*product)(long n, const double* a, const double* b, double* out);     // A B
};

namespace baseline {
extern const Kernel kKernel;
}
namespace avx2 {
extern const Kernel kKernel;
}

}  // namespace sabci::linalg
