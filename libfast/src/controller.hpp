// Controllers the turbine calls once per communication interval: a
// Bladed-style shared library (DISCON), or a C function.
#pragma once

#include <memory>
#include <string>

#include "libfast.h"

namespace lf {

class Controller {
  public:
    virtual ~Controller() = default;
    // 0: go on; < 0: stop the run; > 0: go on with a warning (io.message).
    virtual int call(lf_controller_io &io) = 0;
};

// Loads a private copy of the library (its global state is this instance's
// alone). On failure returns null with the reason in `error`.
std::unique_ptr<Controller> load_bladed_controller(const std::string &library, const std::string &infile,
                                                   const std::string &outname, std::string &error);

std::unique_ptr<Controller> callback_controller(lf_controller_fn fn, void *user);

}  // namespace lf
