// Every way a plugin library can fail to load, and the lifetime rule (an object never outlives
// its library).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "test_util.hpp"
#include "yolotag/library_crash_error.hpp"
#include "yolotag/plugin_library.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/detector.hpp"
#include "yolotag/sink.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {
std::string fixture(const std::string& dir, const std::string& file) {
  return std::string(FIXTURE_DIR) + "/" + dir + "/" + file;
}
template <class E>
std::string expect_load_error(const std::string& file) {
  try {
    PluginLibrary::open(file);
  } catch (const E& e) {
    EXPECT_EQ(e.path(), file);
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << "message must name the file";
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong error type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error for " << file;
  return "";
}
}  // namespace

TEST(PluginLoader, MissingEntryPoint) {
  const auto m = expect_load_error<MissingEntryPointError>(fixture("missing_entry", "missing_entry.so"));
  EXPECT_NE(m.find("yolotag_plugin_descriptor"), std::string::npos) << m;
}

TEST(PluginLoader, AbiMismatchNamesBothVersions) {
  const std::string file = fixture("abi_mismatch", "abi_mismatch.so");
  try {
    PluginLibrary::open(file);
    FAIL() << "no error";
  } catch (const AbiMismatchError& e) {
    EXPECT_EQ(e.found(), 999u);
    EXPECT_EQ(e.expected(), kAbiVersion);
    EXPECT_NE(std::string(e.what()).find("999"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos);
  }
}

TEST(PluginLoader, UnknownKind) {
  const auto m = expect_load_error<UnknownKindError>(fixture("unknown_kind", "unknown_kind.so"));
  EXPECT_NE(m.find("kind 42"), std::string::npos) << m;
}

TEST(PluginLoader, BadNameIsAnInvalidDescriptor) {
  const auto m = expect_load_error<InvalidDescriptorError>(fixture("bad_name", "bad_name.so"));
  EXPECT_NE(m.find("Bad Name!"), std::string::npos) << m;
}

TEST(PluginLoader, NotASharedObject) {
  const auto m = expect_load_error<LibraryOpenError>(fixture("not_elf", "not_a_library.so"));
  EXPECT_NE(m.find("dlopen failed"), std::string::npos) << m;
}

TEST(PluginLoader, KindThatLiesAboutItsClassIsRefusedAtCreate) {
  auto lib = PluginLibrary::open(fixture("wrong_class", "wrong_class.so"));
  EXPECT_EQ(lib->kind(), PluginKind::kDetector);
  EXPECT_THROW(lib->create_as<Detector>(), InvalidDescriptorError);
}

TEST(PluginLoader, DuplicateNameInOneDirectoryIsAnErrorNamingBothFiles) {
  PluginRegistry r;
  r.scan({std::string(FIXTURE_DIR) + "/duplicate"});
  ASSERT_EQ(r.failures().size(), 1u);
  EXPECT_EQ(r.failures()[0].type, "DuplicatePluginError");
  EXPECT_NE(r.failures()[0].error.find("dup_a.so"), std::string::npos) << r.failures()[0].error;
  EXPECT_NE(r.failures()[0].error.find("dup_b.so"), std::string::npos) << r.failures()[0].error;
  // Asking for the ambiguous name is refused rather than answered with either library.
  try {
    r.get(PluginKind::kSink, "dup");
    FAIL() << "no error";
  } catch (const UnknownPluginError& e) {
    EXPECT_NE(std::string(e.what()).find("ambiguous"), std::string::npos) << e.what();
  }
  // add() itself throws the typed error.
  PluginRegistry r2;
  r2.add(PluginLibrary::open(std::string(FIXTURE_DIR) + "/duplicate/dup_a.so"), 0);
  EXPECT_THROW(r2.add(PluginLibrary::open(std::string(FIXTURE_DIR) + "/duplicate/dup_b.so"), 0),
               DuplicatePluginError);
}

TEST(PluginLoader, OneLibraryMayDeclareSeveralPlugins) {
  const std::string file = std::string(FIXTURE_DIR) + "/two_plugins/two_plugins.so";
  const auto all = PluginLibrary::open_all(file);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0]->name(), "pair_a");
  EXPECT_EQ(all[1]->name(), "pair_b");
  EXPECT_THROW(PluginLibrary::open(file), InvalidDescriptorError);
  PluginRegistry r;
  r.scan({std::string(FIXTURE_DIR) + "/two_plugins"});
  EXPECT_EQ(r.names(PluginKind::kSink), (std::vector<std::string>{"pair_a", "pair_b"}));
  // Each plugin's objects keep the one library loaded.
  StagePtr<Sink> sink = r.get(PluginKind::kSink, "pair_b")->create_as<Sink>();
  sink->configure(Params(), StageContext());
}

TEST(PluginLoader, EarlierDirectoryShadowsALaterOne) {
  PluginRegistry r;
  r.add(PluginLibrary::open(std::string(FIXTURE_DIR) + "/duplicate/dup_b.so"), 1);
  r.add(PluginLibrary::open(std::string(FIXTURE_DIR) + "/duplicate/dup_a.so"), 0);
  EXPECT_EQ(r.find("dup")->path().filename(), "dup_a.so");
  ASSERT_EQ(r.shadowed().size(), 1u);
  EXPECT_EQ(r.shadowed()[0]->path().filename(), "dup_b.so");
}

TEST(PluginLoader, BrokenLibrariesDoNotHideGoodOnesAndAreNamedOnLookup) {
  PluginRegistry r;
  r.scan({std::string(FIXTURE_DIR) + "/missing_entry", TEST_PLUGIN_DIR});
  EXPECT_NE(r.find("test_source"), nullptr);
  try {
    r.get(PluginKind::kSource, "camra");
    FAIL() << "no error";
  } catch (const UnknownPluginError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown source plugin 'camra'"), std::string::npos) << m;
    EXPECT_NE(m.find("test_source"), std::string::npos) << "lists the available sources: " << m;
    EXPECT_NE(m.find("missing_entry.so"), std::string::npos) << "names the library that failed: " << m;
  }
  try {
    r.get(PluginKind::kSink, "test_source");
    FAIL() << "no error";
  } catch (const UnknownPluginError& e) {
    EXPECT_NE(std::string(e.what()).find("is a source, not a sink"), std::string::npos) << e.what();
  }
}

TEST(PluginLoader, AStageKeepsItsLibraryLoadedAndTheLibraryStaysAfterIt) {
  // A private copy: other tests of this process keep the original loaded.
  const fs::path dir = test::fresh_dir("lifetime");
  std::filesystem::copy_file(std::string(TEST_PLUGIN_DIR) + "/test_null_sink.so", dir / "lifetime_copy.so");
  const std::string file = (dir / "lifetime_copy.so").string();
  StagePtr<Sink> sink;
  {
    auto lib = PluginLibrary::open(file);
    sink = lib->create_as<Sink>();
  }  // the last other reference to the library is gone
  void* still = dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(still, nullptr) << "library unloaded while its object lives";
  dlclose(still);
  sink->configure(Params({{"fail_at", ParamValue(std::int64_t(-1))}, {"fail_with", ParamValue(std::string("stage_error"))},
                         {"sleep_ms", ParamValue(0.0)}, {"say_at_close", ParamValue(std::string())}}),
                  StageContext());
  sink->write(FrameResult());  // runs code from the library
  sink.reset();
  // Opened RTLD_NODELETE: a plugin library, once loaded, stays for the life of the process.
  void* after = dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
  EXPECT_NE(after, nullptr) << "library unloaded after its last object";
  if (after != nullptr) dlclose(after);
}

TEST(PluginLoader, SearchPathOrder) {
  setenv("YOLOTAG_PLUGIN_PATH", "/tmp/env_a:/tmp/env_b", 1);
  const auto path = PluginRegistry::search_path({"/tmp/cli_dir"});
  unsetenv("YOLOTAG_PLUGIN_PATH");
  ASSERT_GE(path.size(), 4u);
  EXPECT_EQ(path[0], "/tmp/cli_dir");
  EXPECT_EQ(path[1], "/tmp/env_a");
  EXPECT_EQ(path[2], "/tmp/env_b");
  EXPECT_EQ(path[3].filename(), "plugins");  // beside libyolotag: the build tree here
  EXPECT_NE(path[3].string().find("lib/yolotag/plugins"), std::string::npos);
}

TEST(PluginLoader, APluginTheBuildSkippedIsExplainedByItsNote) {
  const fs::path dir = test::fresh_dir("skipped");
  test::write_file(dir / "yolotag_source_bag.skipped", "plugin 'bag' (source) was not built: it needs ROS 1\n");
  PluginRegistry r;
  r.scan({dir});
  try {
    r.get(PluginKind::kSource, "bag");
    FAIL() << "no error";
  } catch (const UnknownPluginError& e) {
    EXPECT_EQ(std::string(e.what()), "plugin 'bag' (source) was not built: it needs ROS 1");
  }
}

// Issue 13 finding: a broken library that would shadow a plugin of a later directory (a user's
// rebuilt replacement that no longer loads) made the later one run silently.
TEST(PluginLoader, ABrokenLibraryShadowingAPluginIsAnErrorNotASilentFallBack) {
  const fs::path dir = test::fresh_dir("broken_shadow");
  fs::copy_file(std::string(FIXTURE_DIR) + "/not_elf/not_a_library.so", dir / "yolotag_source_test_source.so");
  PluginRegistry r;
  r.scan({dir, TEST_PLUGIN_DIR});
  EXPECT_NE(r.find("test_source"), nullptr) << "the later plugin still loads (--list-plugins shows both)";
  try {
    r.get(PluginKind::kSource, "test_source");
    FAIL() << "the broken replacement was ignored silently";
  } catch (const UnknownPluginError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plugin 'test_source': " + (dir / "yolotag_source_test_source.so").string() + " failed to load"),
              std::string::npos) << m;
    EXPECT_NE(m.find("comes before"), std::string::npos) << m;
  }
  // Other plugins of the later directory are unaffected; behind the good one, a broken copy is.
  EXPECT_NO_THROW(r.get(PluginKind::kDetector, "test_detector"));
  PluginRegistry later;
  later.scan({TEST_PLUGIN_DIR, dir});
  EXPECT_NO_THROW(later.get(PluginKind::kSource, "test_source"));
}

// ---- issue 13: a library that kills whoever loads it (constructor aborts, segfaults, calls
// exit(), hangs; schema() segfaults) is found in a probe process, never in the caller. Before
// the probe, each of these took the test binary down (and `--validate` with it).
namespace {
std::string dies_on_load(const std::string& way) {
  return fixture("dies_on_load", "dies_on_load_" + way + ".so");
}
// The hanging library costs the probe's whole time limit: keep it short here.
struct ShortProbeTimeout {
  ShortProbeTimeout() { setenv("YOLOTAG_PLUGIN_LOAD_TIMEOUT_S", "1", 1); }
  ~ShortProbeTimeout() { unsetenv("YOLOTAG_PLUGIN_LOAD_TIMEOUT_S"); }
};
}  // namespace

TEST(PluginLoader, ALibraryThatDiesWhileLoadingIsAnErrorNamingTheFileAndHow) {
  ShortProbeTimeout short_timeout;
  const std::pair<const char*, const char*> cases[] = {
      {"abort", "crashed while loading (SIGABRT); its last output: dies_on_load: assertion failed in the constructor"},
      {"segfault", "crashed while loading (SIGSEGV)"},
      {"exit", "called exit(3) while loading"},
      {"hang", "hung while loading: no answer within 1 s (killed"},
      {"schema_segfault", "crashed while loading (SIGSEGV)"},
  };
  for (const auto& [way, how] : cases) {
    const auto start = std::chrono::steady_clock::now();
    const std::string m = expect_load_error<LibraryCrashError>(dies_on_load(way));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(m.find(dies_on_load(way) + ": " + how), std::string::npos) << way << ": " << m;
    EXPECT_LT(s, 10.0) << way << ": the probe must end within its limit";
    // Never loaded into this process, so nothing of it can run here later.
    EXPECT_EQ(dlopen(dies_on_load(way).c_str(), RTLD_NOW | RTLD_NOLOAD), nullptr) << way;
  }
}

TEST(PluginLoader, LibrariesThatDieWhileLoadingLeaveTheOthersWorking) {
  ShortProbeTimeout short_timeout;
  PluginRegistry r;
  r.scan({std::string(FIXTURE_DIR) + "/dies_on_load", TEST_PLUGIN_DIR});
  ASSERT_EQ(r.failures().size(), 5u);
  for (const auto& f : r.failures()) {
    EXPECT_EQ(f.type, "LibraryCrashError") << f.error;
    EXPECT_NE(f.error.find(f.file.string()), std::string::npos) << f.error;
  }
  EXPECT_NO_THROW(r.get(PluginKind::kSource, "test_source"));
  EXPECT_NO_THROW(r.get(PluginKind::kSink, "test_null_sink"));
  auto sink = r.get(PluginKind::kSink, "test_null_sink")->create_as<Sink>();
  EXPECT_NE(sink, nullptr);
}

TEST(PluginLoader, ALibraryThatDiesWhileLoadingAndShadowsAPluginIsAnError) {
  const fs::path dir = test::fresh_dir("dying_shadow");
  fs::copy_file(dies_on_load("abort"), dir / "yolotag_source_test_source.so");
  PluginRegistry r;
  r.scan({dir, TEST_PLUGIN_DIR});
  try {
    r.get(PluginKind::kSource, "test_source");
    FAIL() << "the crashing replacement was ignored silently";
  } catch (const UnknownPluginError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plugin 'test_source': " + (dir / "yolotag_source_test_source.so").string() + " failed to load"),
              std::string::npos) << m;
    EXPECT_NE(m.find("crashed while loading (SIGABRT)"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(r.get(PluginKind::kDetector, "test_detector"));
}
