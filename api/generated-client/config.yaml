# openapi-python-client settings for the contract check (api/generated-client/run.sh).
# The generator has no decoder for application/yaml (GET /openapi.yaml); read
# it as text, which YAML is.
content_type_overrides:
  application/yaml: text/plain
# No formatter in the test venv: the generated code is imported, not committed.
post_hooks: []
