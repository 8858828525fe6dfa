// The AVX2 + FMA kernel: this file alone is compiled with -mavx2 -mfma (core/CMakeLists.txt),
// and runs only where the processor reports both (spd.cpp). Eigen's templates are instantiated
// here in a namespace of their own (the macro below renames Eigen's), so that no instantiation
// compiled for AVX2 is merged by the linker with the baseline one of the same name: the rest of
// the program never runs an AVX2 instruction. tests/linalg checks this object defines no weak
// symbol outside sabci::linalg::avx2 and that namespace.
#define Eigen sabci_eigen_avx2
#include "../kernels.hpp"

#define SABCI_KERNEL_NS avx2
#define SABCI_KERNEL_NAME "avx2+fma"
#include "../kernel_body.ipp"
