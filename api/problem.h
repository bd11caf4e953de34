#pragma once
// Errors in requests as RFC 9457 problem details. A parser collects every FieldProblem it finds
// (the JSON pointer of the offending field, the value it had, the rule it broke) and throws them
// together as one RequestError; the server answers 422 with them, the CLI prints them.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace subfdc::api {

struct FieldProblem {
  std::string pointer;   ///< RFC 6901 JSON pointer into the request document ("" is the root).
  nlohmann::json value;  ///< The offending value (null when the field is missing).
  std::string rule;      ///< What the value must satisfy, in words.
};

/// A request document that is well-formed JSON but breaks one or more rules (HTTP 422).
class RequestError : public std::runtime_error {
 public:
  explicit RequestError(std::vector<FieldProblem> problems);
  const std::vector<FieldProblem>& problems() const { return problems_; }

 private:
  std::vector<FieldProblem> problems_;
};

/// `base` + "/" + the RFC 6901 escape of `token` ('~' -> "~0", '/' -> "~1").
std::string AppendPointer(const std::string& base, const std::string& token);
std::string AppendPointer(const std::string& base, std::size_t index);

/// An RFC 9457 problem document: {type, title, status, detail[, instance][, errors]}; `errors`
/// holds each problem as {pointer, value, rule}. Use with content type application/problem+json.
nlohmann::json ProblemJson(int status, const std::string& title, const std::string& detail,
                           const std::vector<FieldProblem>& problems = {},
                           const std::string& instance = "");

/// The one-line human text of a RequestError: "pointer: rule (value v); ...".
std::string Describe(const std::vector<FieldProblem>& problems);

}  // namespace subfdc::api
