# Spectral's OpenAPI ruleset, unchanged: lint.test.js requires no finding on api/openapi.json.
extends: ["spectral:oas"]
