# Sourced by the study scripts: pin LibTorch's, oneDNN's and OpenBLAS's kernel choice to what every
# x86-64 CPU with AVX2 runs, so training (one thread) is bitwise the same on another machine with
# the same packages (docs/models.md, "Reproducibility"). A variable already set is kept.
export ATEN_CPU_CAPABILITY="${ATEN_CPU_CAPABILITY:-avx2}"
export ONEDNN_MAX_CPU_ISA="${ONEDNN_MAX_CPU_ISA:-AVX2}"
export OPENBLAS_CORETYPE="${OPENBLAS_CORETYPE:-Haswell}"
