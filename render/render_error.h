#pragma once

#include <stdexcept>
#include <string>

namespace subfdc::render {

/// Thrown for every failure of the render library: invalid figure input (the message names the
/// field, the value and the rule), no offscreen GL context, a missing font, a PNG I/O error.
/// Never an abort: the server maps it to an HTTP error (503 when no context can be made).
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error("render: " + what) {}
};

/// Thrown only when no GL context can be created or made current, or the context lacks what the
/// renderer needs (OpenGL 3.3, 4x multisampling): a subclass, so a caller can tell "the service
/// cannot render now" from "this input is bad".
class ContextError : public RenderError {
 public:
  explicit ContextError(const std::string& what) : RenderError(what) {}
};

}  // namespace subfdc::render
