# Training sweep on one GPU. From the repository root (create the mounted folders first, or Docker
# creates them owned by root and the container's uid 1000 cannot write there):
#   mkdir -p outputs multirun
#   GIT_REVISION="$(git rev-parse HEAD)" docker compose -f docker/compose.yaml up --build
# Other sweeps: docker compose -f docker/compose.yaml run --rm train -m reward=dq seed=3
services:
  train:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        GIT_REVISION: ${GIT_REVISION:-unknown}
    image: handover:latest
    # Hydra multirun: 2 rewards x 3 seeds, one job after the other.
    command: ["-m", "reward=dq,euler", "seed=0,1,2"]
    volumes:
      # Paths are relative to this file: ../outputs is the repository's outputs/.
      - ../outputs:/workspace/outputs
      - ../multirun:/workspace/multirun
      # Compiled Warp kernels survive container restarts.
      - warp-cache:/cache/warp
    deploy:
      resources:
        reservations:
          devices:
            - driver: nvidia
              count: 1
              capabilities: [gpu]

volumes:
  warp-cache:
