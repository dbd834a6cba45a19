#pragma once
// Objects that several stages of one run share: a vehicle link that the source reads video from
// and a controller sink sends commands through, a command channel from a sink back to the
// source. GStreamer's GstContext and MediaPipe's side packets serve the same need.
//
// Contract:
// - Named: one object per name per run; the first stage that asks creates it (configure()
//   order: sinks, then the source, the filter, the solver, the detector), later ones get the
//   same object. Asking for a name with another type is a ConfigError.
// - Lifetime: the run's. The runtime drops its references after every stage is closed;
//   the object dies with the last stage that holds it. The plugin library that created it stays
//   loaded until then.
// - Threads: stages run on their own threads, so every shared object must be thread-safe in all
//   its methods. Its on_run_ending() is called (from the runtime's thread) as soon as the run
//   starts to end — end of input, a stage's error, a stop request — and must wake every thread
//   blocked on the object, so that no stage waits forever for a peer that has stopped.

#include <functional>
#include <memory>
#include <string>
#include <type_traits>

#include "yolotag/errors.hpp"

namespace yolotag {

class SharedObject {
 public:
  virtual ~SharedObject();
  // The run is ending: wake waiters, refuse new waits. Thread-safe; may be called more than once.
  virtual void on_run_ending() {}
};

// A stage's view of the run's shared objects (StageContext::shared).
class SharedObjects {
 public:
  virtual ~SharedObjects();

  // The object called `name`, created by `make` (returning std::unique_ptr<T>) when no stage
  // created it before. Throws ConfigError when `name` holds another type.
  template <class T, class Make>
  std::shared_ptr<T> get_or_create(const std::string& name, Make&& make) {
    static_assert(std::is_base_of_v<SharedObject, T>, "shared objects derive from yolotag::SharedObject");
    const std::function<std::unique_ptr<SharedObject>()> factory = [&]() -> std::unique_ptr<SharedObject> {
      return make();
    };
    return typed<T>(name, find_or_make(name, &factory));
  }
  // The object called `name`, or null when no stage created it (yet).
  template <class T>
  std::shared_ptr<T> find(const std::string& name) {
    std::shared_ptr<SharedObject> object = find_or_make(name, nullptr);
    return object ? typed<T>(name, std::move(object)) : nullptr;
  }

 protected:
  virtual std::shared_ptr<SharedObject> find_or_make(
      const std::string& name, const std::function<std::unique_ptr<SharedObject>()>* make) = 0;
  virtual std::string stage_name() const = 0;

 private:
  template <class T>
  std::shared_ptr<T> typed(const std::string& name, std::shared_ptr<SharedObject> object) {
    T* cast = dynamic_cast<T*>(object.get());
    if (cast == nullptr)
      throw ConfigError(stage_name(), "shared object '" + name + "' exists with another type than the one asked for");
    return std::shared_ptr<T>(std::move(object), cast);
  }
};

}  // namespace yolotag
