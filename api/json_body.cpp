#include "api/json_body.h"

#include <string>

namespace subfdc::api {

namespace {

using Event = nlohmann::json::parse_event_t;

/// Thrown from the parser callback; it carries the bound's message out of the parser.
struct BoundExceeded {
  std::string message;
};

}  // namespace

nlohmann::json ParseJsonBody(std::string_view text) {
  // The callback sees each container as it opens (with its depth) and closes (with its items),
  // and each string key and value, so a bound stops the parse as soon as it is broken.
  const nlohmann::json::parser_callback_t check = [](int depth, Event event,
                                                     nlohmann::json& parsed) {
    if ((event == Event::object_start || event == Event::array_start) &&
        static_cast<std::size_t>(depth) >= kMaxJsonDepth) {
      throw BoundExceeded{"nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels"};
    }
    if (event == Event::array_end && parsed.size() > kMaxJsonArrayItems) {
      throw BoundExceeded{"an array of " + std::to_string(parsed.size()) + " items (at most " +
                          std::to_string(kMaxJsonArrayItems) + ")"};
    }
    if ((event == Event::key || event == Event::value) && parsed.is_string() &&
        parsed.get_ref<const std::string&>().size() > kMaxJsonStringBytes) {
      throw BoundExceeded{"a string of " +
                          std::to_string(parsed.get_ref<const std::string&>().size()) +
                          " bytes (at most " + std::to_string(kMaxJsonStringBytes) + ")"};
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), check);
  } catch (const BoundExceeded& e) {
    throw JsonBodyError("JSON beyond the limits: " + e.message);
  } catch (const nlohmann::json::parse_error& e) {
    throw JsonBodyError(std::string("malformed JSON: ") + e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    // Valid JSON text with a number no double holds (1e999): unreadable, like malformed JSON.
    throw JsonBodyError(std::string("unreadable JSON: ") + e.what());
  }
}

}  // namespace subfdc::api
