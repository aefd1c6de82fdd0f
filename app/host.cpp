#include "app/host.hpp"

#include <cstdio>
#include <cstring>
#include <string>

#include "sim/kernel.hpp"

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace gs {

std::string cpu_model() {
  // The model name as /proc/cpuinfo and lscpu give it (a hypervisor may show another CPUID
  // brand string to user space than it gave the kernel at boot), else CPUID's brand string.
  std::string name;
  if (std::FILE* f = std::fopen("/proc/cpuinfo", "r")) {
    char line[512];
    while (name.empty() && std::fgets(line, sizeof line, f))
      if (std::strncmp(line, "model name", 10) == 0)
        if (const char* colon = std::strchr(line, ':')) name = colon + 1;
    std::fclose(f);
  }
#if defined(__x86_64__)
  unsigned regs[12] = {};
  unsigned top = 0, b = 0, c = 0, d = 0;
  if (name.empty() && __get_cpuid(0x80000000u, &top, &b, &c, &d) != 0 && top >= 0x80000004u) {
    for (unsigned k = 0; k < 3; ++k)
      __get_cpuid(0x80000002u + k, &regs[4 * k], &regs[4 * k + 1], &regs[4 * k + 2], &regs[4 * k + 3]);
    char brand[49] = {};
    std::memcpy(brand, regs, 48);
    name = brand;
  }
#endif
  const auto first = name.find_first_not_of(" \t");
  name = first == std::string::npos ? "unknown" : name.substr(first, name.find_last_not_of(" \t\n") - first + 1);
#if defined(__x86_64__)
  // Family and model as the kernel reports them (base family + extended family, etc.).
  unsigned eax = 0;
  if (__get_cpuid(1u, &eax, &b, &c, &d) != 0) {
    const unsigned base = (eax >> 8) & 0xf, family = base == 0xf ? base + ((eax >> 20) & 0xff) : base;
    const unsigned model = ((eax >> 4) & 0xf) | (base == 0x6 || base == 0xf ? ((eax >> 16) & 0xf) << 4 : 0u);
    name += " (family " + std::to_string(family) + ", model " + std::to_string(model) + ")";
  }
#endif
  return name;
}

std::string kernel_report() {
  std::string variants;
  for (KernelVariant v : kKernelVariants) {
    if (!kernel_variant_built(v)) continue;
    if (!variants.empty()) variants += ", ";
    variants += kernel_variant_name(v);
  }
  return std::string("kernels: ") + kernel_variant() + " (built: " + variants + "; GS_KERNEL_VARIANT selects)\n" +
         "cpu: " + cpu_model() + "; flags: " + cpu_flags();
}

}  // namespace gs
