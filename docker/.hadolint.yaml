# Read by tests/test_dockerfile.py (passed with --config, so a user's global config cannot change
# the verdict). Any finding, down to "info", fails; justified exceptions are inline
# `# hadolint ignore=` comments next to the instruction they concern.
failure-threshold: info
