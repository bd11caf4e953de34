#pragma once
// Transparent huge pages for a large buffer that is about to be filled. A run that keeps its
// samples (RunOptions::keep_samples) fills megabytes of memory fresh from the kernel, one page
// fault per 4 KiB page; on the project's virtual machine those faults were about half of a
// server run's CPU time (docs/performance.md, "Huge pages for a run's kept samples"). Where the
// kernel leaves huge pages to madvise (/sys/kernel/mm/transparent_hugepage/enabled = madvise, the
// Debian default), asking for them turns up to 512 faults into one.

#include <cstddef>

namespace subfdc::experiment {

/// Asks the kernel to back the whole 2 MiB-aligned pages inside [data, data + bytes) with huge
/// pages (madvise MADV_HUGEPAGE) when they are first touched. Only a hint: it changes no byte,
/// does nothing for a null `data`, a range that holds no whole huge page or where the kernel has
/// no transparent huge pages, and never fails. 2 MiB is the huge page of x86-64 and of arm64
/// with 4 KiB pages; elsewhere the advice is harmless and has no effect.
void AdviseHugePages(const void* data, std::size_t bytes);

}  // namespace subfdc::experiment
