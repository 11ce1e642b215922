// glibc malloc returns large freed buffers to the OS, so every training step of a torch model
// page-faults its activations in afresh, which is slow on these VMs (docs/models.md, "Training";
// measured 2-2.5x on ftncfm_train). This keeps up to 32 MiB blocks on the heap and never trims it:
// the programmatic form of GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:
// glibc.malloc.trim_threshold=... for the whole process.
#pragma once

namespace ftncfm {

// Idempotent; returns false when glibc refused a setting.
bool tuneMallocForTorch();

}  // namespace ftncfm
