#include "yolotag/plugin_registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "plugin_probe.hpp"
#include "yolotag/library_crash_error.hpp"

namespace yolotag {

namespace fs = std::filesystem;

namespace {
// The folder of libyolotag.so itself: plugins live in <its dir>/yolotag/plugins, in the build
// tree and in an install alike.
fs::path runtime_library_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&runtime_library_dir), &info) == 0 || info.dli_fname == nullptr)
    return {};
  std::error_code ec;
  fs::path p = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path() : p.parent_path();
}

// The plugin name a library's file claims: yolotag_<kind>_<name>.so, else the stem.
std::string claimed_name(const fs::path& file) {
  const std::string stem = file.stem().string();
  for (const char* kind : {"source", "detector", "solver", "filter", "sink"}) {
    const std::string prefix = std::string("yolotag_") + kind + "_";
    if (stem.rfind(prefix, 0) == 0) return stem.substr(prefix.size());
  }
  return stem;
}

std::string type_name(const PluginLoadError& e) {
  if (dynamic_cast<const MissingEntryPointError*>(&e)) return "MissingEntryPointError";
  if (dynamic_cast<const AbiMismatchError*>(&e)) return "AbiMismatchError";
  if (dynamic_cast<const UnknownKindError*>(&e)) return "UnknownKindError";
  if (dynamic_cast<const DuplicatePluginError*>(&e)) return "DuplicatePluginError";
  if (dynamic_cast<const InvalidDescriptorError*>(&e)) return "InvalidDescriptorError";
  if (dynamic_cast<const LibraryOpenError*>(&e)) return "LibraryOpenError";
  if (dynamic_cast<const LibraryCrashError*>(&e)) return "LibraryCrashError";
  return "PluginLoadError";
}
}  // namespace

std::vector<fs::path> PluginRegistry::search_path(const std::vector<fs::path>& extra_dirs) {
  std::vector<fs::path> dirs(extra_dirs.begin(), extra_dirs.end());
  if (const char* env = std::getenv("YOLOTAG_PLUGIN_PATH")) {
    std::stringstream in(env);
    std::string item;
    while (std::getline(in, item, ':'))
      if (!item.empty()) dirs.emplace_back(item);
  }
  const fs::path here = runtime_library_dir();
  if (!here.empty()) dirs.push_back(here / "yolotag" / "plugins");
  dirs.emplace_back(YOLOTAG_INSTALL_PLUGIN_DIR);
  // Drop repeats (the build tree can be the install prefix), keeping the first.
  std::vector<fs::path> unique;
  for (const auto& d : dirs) {
    std::error_code ec;
    fs::path key = fs::weakly_canonical(d, ec);
    if (ec) key = d;
    if (std::find(unique.begin(), unique.end(), key) == unique.end()) unique.push_back(key);
  }
  return unique;
}

void PluginRegistry::scan(const std::vector<fs::path>& dirs) {
  struct Found {
    fs::path file;
    int priority;
  };
  std::vector<Found> found;
  int priority = 0;
  for (const auto& dir : dirs) {
    dirs_.push_back(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      ++priority;
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".so") files.push_back(entry.path());
      if (entry.path().extension() == ".skipped") read_skip_note(entry.path());
    }
    std::sort(files.begin(), files.end());  // deterministic: name order
    for (auto& file : files) found.push_back({std::move(file), priority});
    ++priority;
  }

  // Every library not loaded yet goes through one probe process (PluginLibrary::open_all would
  // fork one per file; one for all loads their shared dependencies once).
  std::vector<std::size_t> to_probe;
  for (std::size_t i = 0; i < found.size(); ++i)
    if (!detail::already_loaded(found[i].file)) to_probe.push_back(i);
  std::vector<std::string> crashed(found.size());
  if (!to_probe.empty()) {
    std::vector<std::vector<std::shared_ptr<PluginLibrary>>> kept;  // the probe keeps each loaded
    const auto probe = detail::probe_each(
        to_probe.size(),
        [&](std::size_t k) {
          detail::SkipProbe in_the_probe;
          kept.push_back(PluginLibrary::open_all(found[to_probe[k]].file));
        },
        detail::probe_timeout());
    for (std::size_t k = 0; k < to_probe.size(); ++k) crashed[to_probe[k]] = probe[k];
  }

  detail::SkipProbe probed;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const fs::path& file = found[i].file;
    try {
      if (!crashed[i].empty()) throw LibraryCrashError(file.string(), crashed[i]);
      // One library may declare several plugins; each is registered on its own.
      for (auto& library : PluginLibrary::open_all(file)) add(std::move(library), found[i].priority);
    } catch (const DuplicatePluginError& e) {
      failures_.push_back({file, e.what(), type_name(e)});
      ambiguous_.emplace_back(e.name(), e.what());
    } catch (const PluginLoadError& e) {
      failures_.push_back({file, e.what(), type_name(e)});
    }
  }
}

void PluginRegistry::read_skip_note(const fs::path& file) {
  // yolotag_<kind>_<name>.skipped
  const std::string stem = file.stem().string();
  static const char* kinds[] = {"source", "detector", "solver", "filter", "sink"};
  for (const char* kind : kinds) {
    const std::string prefix = std::string("yolotag_") + kind + "_";
    if (stem.rfind(prefix, 0) != 0) continue;
    std::ifstream in(file);
    std::string note((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    while (!note.empty() && (note.back() == '\n' || note.back() == ' ')) note.pop_back();
    skipped_.emplace_back(stem.substr(prefix.size()), note);
    return;
  }
}

void PluginRegistry::add(std::shared_ptr<const PluginLibrary> library, int priority) {
  for (auto& entry : entries_) {
    if (entry.library->name() != library->name()) continue;
    if (entry.priority == priority)
      throw DuplicatePluginError(library->path().string(), entry.library->path().string(), library->name());
    if (priority < entry.priority) {
      shadowed_.push_back(entry);
      entry = Entry{std::move(library), priority};
    } else {
      shadowed_.push_back(Entry{std::move(library), priority});
    }
    return;
  }
  entries_.push_back(Entry{std::move(library), priority});
}

std::shared_ptr<const PluginLibrary> PluginRegistry::find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.library->name() == name) return e.library;
  return nullptr;
}

std::vector<std::string> PluginRegistry::names(PluginKind kind) const {
  std::vector<std::string> out;
  for (const auto& e : entries_)
    if (e.library->kind() == kind) out.push_back(e.library->name());
  std::sort(out.begin(), out.end());
  return out;
}

std::shared_ptr<const PluginLibrary> PluginRegistry::get(PluginKind kind, const std::string& name) const {
  // A duplicate in one directory makes the name ambiguous: refuse it rather than pick one.
  for (const auto& [ambiguous_name, message] : ambiguous_)
    if (ambiguous_name == name) throw UnknownPluginError("plugin '" + name + "' is ambiguous: " + message);
  auto lib = find(name);
  int found_priority = 0;
  for (const auto& e : entries_)
    if (e.library == lib) found_priority = e.priority;
  // A library that failed to load and claims this name (yolotag_<kind>_<name>.so) from a folder
  // searched before the plugin found: a broken replacement must not silently run the original.
  for (const PluginLoadFailure& f : failures_) {
    if (claimed_name(f.file) != name) continue;
    const auto dir = std::find_if(dirs_.begin(), dirs_.end(), [&](const fs::path& d) {
      std::error_code ec;
      return fs::equivalent(d, f.file.parent_path(), ec);
    });
    const int priority = static_cast<int>(dir - dirs_.begin());
    if (lib && priority > found_priority) continue;
    std::string msg = "plugin '" + name + "': " + f.file.string() + " failed to load";
    if (lib) msg += " (it comes before " + lib->path().string() + " in the search path)";
    throw UnknownPluginError(msg + ": " + f.error + "; fix or remove that library");
  }
  if (lib && lib->kind() == kind) return lib;
  if (!lib)
    for (const auto& [skipped_name, note] : skipped_)
      if (skipped_name == name) throw UnknownPluginError(note);
  std::ostringstream msg;
  if (lib) {
    msg << "plugin '" << name << "' is a " << to_string(lib->kind()) << ", not a " << to_string(kind);
  } else {
    msg << "unknown " << to_string(kind) << " plugin '" << name << "'";
  }
  const auto available = names(kind);
  msg << "; available " << to_string(kind) << "s: ";
  if (available.empty()) msg << "none";
  for (std::size_t i = 0; i < available.size(); ++i) msg << (i ? ", " : "") << available[i];
  msg << " (searched:";
  for (const auto& d : dirs_) msg << ' ' << d.string();
  msg << ")";
  for (const auto& f : failures_) msg << "; could not load " << f.error;
  throw UnknownPluginError(msg.str());
}

std::vector<std::shared_ptr<const PluginLibrary>> PluginRegistry::plugins() const {
  std::vector<std::shared_ptr<const PluginLibrary>> out;
  for (const auto& e : entries_) out.push_back(e.library);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::make_pair(int(a->kind()), a->name()) < std::make_pair(int(b->kind()), b->name());
  });
  return out;
}

std::vector<std::shared_ptr<const PluginLibrary>> PluginRegistry::shadowed() const {
  std::vector<std::shared_ptr<const PluginLibrary>> out;
  for (const auto& e : shadowed_) out.push_back(e.library);
  return out;
}

}  // namespace yolotag
