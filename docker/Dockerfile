# Training image: CUDA runtime and Python 3.12 (Ubuntu 24.04), the project installed as the README says.
# Build from the repository root (compose does this):
#   docker build -f docker/Dockerfile --build-arg GIT_REVISION="$(git rev-parse HEAD)" -t handover .
FROM nvidia/cuda:12.8.1-runtime-ubuntu24.04

ENV DEBIAN_FRONTEND=noninteractive \
    PYTHONUNBUFFERED=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    VIRTUAL_ENV=/opt/venv \
    PATH=/opt/venv/bin:$PATH \
    WARP_CACHE_PATH=/cache/warp

# Ubuntu's archive drops superseded package versions, so apt packages are not pinned (DL3008);
# the base image tag is pinned and every Python package comes from requirements.lock.
# hadolint ignore=DL3008
RUN apt-get update \
    && apt-get install -y --no-install-recommends python3 python3-venv \
    && rm -rf /var/lib/apt/lists/* \
    && python3 -m venv "$VIRTUAL_ENV" \
    && mkdir -p "$WARP_CACHE_PATH" /workspace/outputs /workspace/multirun \
    && chown 1000:1000 "$WARP_CACHE_PATH" /workspace/outputs /workspace/multirun

WORKDIR /workspace
COPY . .
# The pip cache lives in a BuildKit cache mount, so rebuilds after a code change reuse the wheels.
RUN --mount=type=cache,target=/root/.cache/pip \
    pip install -c requirements.lock -e ".[dev]"

# CUDA kernels compiled at build time for these architectures, e.g. --build-arg CUDA_ARCHS="90 89"
# (python -m handover.precompile, no GPU needed; minutes per architecture and format):
# a container's first run then loads them instead of compiling for minutes. Empty: compile on first use.
ARG CUDA_ARCHS=""
# hadolint ignore=SC2086
RUN if [ -n "$CUDA_ARCHS" ]; then python -m handover.precompile --arch $CUDA_ARCHS \
    && chown -R 1000:1000 "$WARP_CACHE_PATH"; fi

# Set last: a new revision must not invalidate the install layer. There is no .git in the image
# (.dockerignore), so handover.logging records this revision in every metrics file.
ARG GIT_REVISION=unknown
ENV HANDOVER_GIT_REVISION=$GIT_REVISION

# Ubuntu's "ubuntu" user (uid 1000), the usual owner of the bind-mounted ./outputs on a workstation.
USER 1000:1000
# Exec form: python is PID 1 and receives SIGTERM from `docker stop`; handover.train turns it into
# a clean shutdown (handover.logging.install_sigterm_handler), so metrics files get their footer.
ENTRYPOINT ["python", "-m", "handover.train"]
