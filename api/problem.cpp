#include "api/problem.h"

namespace subfdc::api {

namespace {

std::string Summary(const std::vector<FieldProblem>& problems) {
  return "invalid request: " + Describe(problems);
}

}  // namespace

RequestError::RequestError(std::vector<FieldProblem> problems)
    : std::runtime_error(Summary(problems)), problems_(std::move(problems)) {}

std::string AppendPointer(const std::string& base, const std::string& token) {
  std::string out = base + "/";
  for (const char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string AppendPointer(const std::string& base, std::size_t index) {
  return base + "/" + std::to_string(index);
}

nlohmann::json ProblemJson(int status, const std::string& title, const std::string& detail,
                           const std::vector<FieldProblem>& problems, const std::string& instance) {
  nlohmann::json doc = {
      {"type", "about:blank"}, {"title", title}, {"status", status}, {"detail", detail}};
  if (!instance.empty()) doc["instance"] = instance;
  if (!problems.empty()) {
    auto& errors = doc["errors"] = nlohmann::json::array();
    for (const auto& p : problems) {
      errors.push_back({{"pointer", p.pointer}, {"value", p.value}, {"rule", p.rule}});
    }
  }
  return doc;
}

std::string Describe(const std::vector<FieldProblem>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += "; ";
    out += (p.pointer.empty() ? std::string("(document)") : p.pointer) + ": " + p.rule;
    if (!p.value.is_null()) out += " (value " + p.value.dump() + ")";
  }
  return out;
}

}  // namespace subfdc::api
