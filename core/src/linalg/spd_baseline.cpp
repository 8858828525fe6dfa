// The baseline kernel: the build's own instruction set.
#include "kernels.hpp"

#define SABCI_KERNEL_NS baseline
#define SABCI_KERNEL_NAME "baseline"
#include "kernel_body.ipp"
