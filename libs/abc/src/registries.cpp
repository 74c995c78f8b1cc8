#include <stdexcept>

#include <abcirl/abc/kernel.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace {

// What KernelRegistry and SchemeRegistry share: named entries in registration order, a
// duplicate refused, a lookup that names the known names when it fails. `Entries` is their
// std::vector<std::pair<std::string, Entry>>; `kind` ("kernel", "scheme") words the messages.
template <typename Entries>
struct Registry {
  using Entry = typename Entries::value_type::second_type;

  static const Entry* find(const Entries& entries, const std::string& name) {
    for (const auto& [entry_name, entry] : entries) {
      if (entry_name == name) return &entry;
    }
    return nullptr;
  }

  static void add(Entries& entries, const char* kind, const std::string& name, Entry entry) {
    if (find(entries, name)) {
      throw std::logic_error(std::string(kind) + " '" + name + "' registered twice");
    }
    entries.push_back({name, std::move(entry)});
  }

  // The entry of `spec`'s name; InputError naming the source, the value and the known names.
  static const Entry& at(const Entries& entries, const char* kind, const Spec& spec) {
    if (const Entry* entry = find(entries, spec.name())) return *entry;
    std::string known;
    for (const auto& [name, entry] : entries) known += (known.empty() ? "" : ", ") + name;
    throw InputError(
        describe_bad_value(spec.what(), kind, "'" + spec.name() + "'", "one of: " + known));
  }

  static std::vector<std::string> names(const Entries& entries) {
    std::vector<std::string> names;
    for (const auto& entry : entries) names.push_back(entry.first);
    return names;
  }

  static const std::string& summary(const Entries& entries, const char* kind,
                                    const std::string& name) {
    if (const Entry* entry = find(entries, name)) return entry->summary;
    throw std::out_of_range(std::string("no ") + kind + " " + name);
  }
};

}  // namespace

KernelRegistry& KernelRegistry::instance() {
  static KernelRegistry registry;
  return registry;
}

void KernelRegistry::add(const std::string& name, const std::string& summary,
                         KernelFactory factory) {
  Registry<Entries>::add(entries_, "kernel", name, {summary, std::move(factory)});
}

Spec KernelRegistry::parse(const std::string& text, const std::string& what) const {
  Spec spec = Spec::parse(text, what);
  (void)Registry<Entries>::at(entries_, "kernel", spec)
      .factory(spec);  // reads, so checks, every value
  spec.finish();
  return spec;
}

std::unique_ptr<Kernel> KernelRegistry::create(const Spec& spec) const {
  return Registry<Entries>::at(entries_, "kernel", spec).factory(spec);
}

std::unique_ptr<Kernel> KernelRegistry::create(const std::string& text,
                                               const std::string& what) const {
  return create(parse(text, what));
}

std::vector<std::string> KernelRegistry::names() const {
  return Registry<Entries>::names(entries_);
}

const std::string& KernelRegistry::summary(const std::string& name) const {
  return Registry<Entries>::summary(entries_, "kernel", name);
}

std::vector<std::string> method_labels(const std::vector<MethodSpec>& methods) {
  std::vector<std::string> labels;
  for (const MethodSpec& method : methods) labels.push_back(method.label());
  return labels;
}

SchemeRegistry& SchemeRegistry::instance() {
  static SchemeRegistry registry;
  return registry;
}

void SchemeRegistry::add(const std::string& name, const std::string& summary,
                         const std::string& default_spec, bool uses_kernel, SchemeFactory factory,
                         std::vector<std::string> default_kernels) {
  Registry<Entries>::add(
      entries_, "scheme", name,
      {summary, default_spec, uses_kernel, std::move(factory), std::move(default_kernels)});
}

bool SchemeRegistry::contains(const std::string& name) const {
  return Registry<Entries>::find(entries_, name) != nullptr;
}

MethodSpec SchemeRegistry::parse(const std::string& method, const std::string& what) const {
  const std::size_t slash = method.find('/');
  const std::string kernel_text = slash == std::string::npos ? "" : method.substr(slash + 1);
  Spec spec = Spec::parse(method.substr(0, slash), what);
  const Entry& entry = Registry<Entries>::at(entries_, "scheme", spec);
  if (entry.uses_kernel && kernel_text.empty()) {
    throw InputError(describe_bad_value(what, "method", "'" + method + "'",
                                        "'" + spec.name() + "/<kernel>', a kernel for scheme '" +
                                            spec.name() + "' (see `abcirl methods`)"));
  }
  if (!entry.uses_kernel && !kernel_text.empty()) {
    throw InputError(describe_bad_value(what, "method", "'" + method + "'",
                                        "'" + spec.name() + "' without a kernel"));
  }
  std::optional<Spec> kernel;
  if (entry.uses_kernel) kernel = KernelRegistry::instance().parse(kernel_text, what);
  (void)entry.factory(spec, kernel ? kernel->canonical() : "");  // reads, so checks, every value
  spec.finish();
  std::string label = spec.canonical();
  if (kernel) {
    label += '/';  // not "/" + ...: GCC 12 -Wrestrict false positive
    label += kernel->canonical();
  }
  return MethodSpec(std::move(spec), std::move(kernel), std::move(label));
}

std::unique_ptr<Scheme> SchemeRegistry::create(const MethodSpec& method) const {
  return Registry<Entries>::at(entries_, "scheme", method.scheme())
      .factory(method.scheme(), method.kernel());
}

std::unique_ptr<Scheme> SchemeRegistry::create(const std::string& method,
                                               const std::string& what) const {
  return create(parse(method, what));
}

std::vector<std::string> SchemeRegistry::default_methods() const {
  std::vector<std::string> methods;
  for (const auto& [name, entry] : entries_) {
    if (entry.default_spec.empty()) continue;  // registered, but not run by default
    if (!entry.uses_kernel) {
      methods.push_back(parse(entry.default_spec, "default methods").label());
      continue;
    }
    const std::vector<std::string> kernels =
        entry.default_kernels.empty() ? KernelRegistry::instance().names() : entry.default_kernels;
    for (const std::string& kernel : kernels) {
      methods.push_back(parse(entry.default_spec + "/" + kernel, "default methods").label());
    }
  }
  return methods;
}

std::vector<std::string> SchemeRegistry::names() const {
  return Registry<Entries>::names(entries_);
}

const std::string& SchemeRegistry::summary(const std::string& name) const {
  return Registry<Entries>::summary(entries_, "scheme", name);
}

}  // namespace abcirl
