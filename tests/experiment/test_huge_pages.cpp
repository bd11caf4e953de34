// AdviseHugePages marks exactly the whole 2 MiB pages inside the range it is given: the kernel's
// own account of the mapping (/proc/self/smaps, "hg" among a mapping's VmFlags) must show the
// advice on the aligned interior and nowhere else, and the bytes must stay as they were.

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "experiment/huge_pages.h"

namespace subfdc::experiment {
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;

struct Mapping {
  std::uintptr_t begin = 0, end = 0;
  bool huge_advised = false;
};

// The mappings of this process that overlap [begin, end), from /proc/self/smaps.
std::vector<Mapping> MappingsOverlapping(std::uintptr_t begin, std::uintptr_t end) {
  std::ifstream smaps("/proc/self/smaps");
  std::vector<Mapping> out;
  std::string line;
  Mapping current;
  bool inside = false;
  while (std::getline(smaps, line)) {
    unsigned long long a = 0, b = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> a >> dash >> b && dash == '-') {
      current = {static_cast<std::uintptr_t>(a), static_cast<std::uintptr_t>(b), false};
      inside = current.begin < end && begin < current.end;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      std::istringstream flags(line.substr(8));
      std::string flag;
      while (flags >> flag) current.huge_advised |= flag == "hg";
      out.push_back(current);
    }
  }
  return out;
}

// An anonymous mapping, unmapped at the end of the scope.
struct AnonymousMapping {
  explicit AnonymousMapping(std::size_t n)
      : length(n),
        data(mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0)) {}
  ~AnonymousMapping() {
    if (data != MAP_FAILED) munmap(data, length);
  }
  AnonymousMapping(const AnonymousMapping&) = delete;
  AnonymousMapping& operator=(const AnonymousMapping&) = delete;
  const std::size_t length;
  void* const data;
};

// Whether this process may advise huge pages at all (a kernel without them, or a sandbox that
// refuses madvise, says no) and reports mapping flags in /proc/self/smaps.
bool CanAdviseHugePages() {
  if (!std::ifstream("/proc/self/smaps")) return false;
  const AnonymousMapping probe(2 * kHugePage);
  if (probe.data == MAP_FAILED) return false;
  const auto begin = reinterpret_cast<std::uintptr_t>(probe.data);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  if (first + kHugePage > begin + probe.length) return true;  // Nothing whole to try: assume so.
  return madvise(reinterpret_cast<void*>(first), kHugePage, MADV_HUGEPAGE) == 0;
}

TEST(HugePages, TheAdviceCoversTheWholeHugePagesInsideTheRangeOnly) {
  if (!CanAdviseHugePages()) GTEST_SKIP() << "no transparent huge pages to advise here";
  // Three huge pages' worth, so that the range holds at least one whole huge page wherever the
  // mapping starts.
  const std::size_t length = 3 * kHugePage;
  const AnonymousMapping mapping(length);
  ASSERT_NE(mapping.data, MAP_FAILED);
  auto* bytes = static_cast<unsigned char*>(mapping.data);
  for (std::size_t i = 0; i < length; i += 4096) bytes[i] = static_cast<unsigned char>(i >> 12);
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(bytes) + 100;
  const std::uintptr_t end = reinterpret_cast<std::uintptr_t>(bytes) + length - 100;
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = end & ~(kHugePage - 1);
  ASSERT_LT(first, last);

  AdviseHugePages(reinterpret_cast<const void*>(begin), end - begin);

  std::uintptr_t advised_begin = 0, advised_end = 0;
  for (const Mapping& m : MappingsOverlapping(reinterpret_cast<std::uintptr_t>(bytes),
                                              reinterpret_cast<std::uintptr_t>(bytes) + length)) {
    if (!m.huge_advised) continue;
    EXPECT_TRUE(advised_end == 0 || advised_end == m.begin) << "one advised stretch";
    if (advised_end == 0) advised_begin = m.begin;
    advised_end = m.end;
  }
  EXPECT_EQ(advised_begin, first);
  EXPECT_EQ(advised_end, last);
  for (std::size_t i = 0; i < length; i += 4096) {
    ASSERT_EQ(bytes[i], static_cast<unsigned char>(i >> 12)) << i;
  }
  // A range without a whole huge page, and a null one, are left alone: the flags are as above.
  AdviseHugePages(bytes, 4096);
  AdviseHugePages(nullptr, length);
  std::size_t advised = 0;
  for (const Mapping& m : MappingsOverlapping(reinterpret_cast<std::uintptr_t>(bytes),
                                              reinterpret_cast<std::uintptr_t>(bytes) + length)) {
    if (m.huge_advised) advised += m.end - m.begin;
  }
  EXPECT_EQ(advised, last - first);
}

}  // namespace
}  // namespace subfdc::experiment
