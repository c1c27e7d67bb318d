# A Ray 2.60 cluster of rllib-office nodes (project name: COMPOSE_PROJECT_NAME or -p): one head, N workers, and a one-shot service that
# submits the paper's sweep. From the repository root:
#   export RAY_AUTH_TOKEN=$(python -c 'import secrets; print(secrets.token_hex(32))')
#   docker compose -f docker/docker-compose.yml up -d --scale ray-worker=4 ray-head ray-worker
#   docker compose -f docker/docker-compose.yml run --rm submit-paper-figure
#   docker compose -f docker/docker-compose.yml down
# Results land in the `shared` volume (/shared/results/sweeps/paper_figure); the dashboard and the
# job API are published on the host's loopback only (127.0.0.1:8265).

x-node: &node
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: rllib-office:2.60.0-py311-cpu
  shm_size: 8gb                       # Ray's object store lives in /dev/shm
  environment:
    RAY_AUTH_MODE: token              # Ray 2.60 token authentication, one token for every node
    RAY_AUTH_TOKEN: ${RAY_AUTH_TOKEN:?set RAY_AUTH_TOKEN (see the header)}
  volumes:
    - shared:/shared                  # Tune's storage and the datasets: the same path on every node

services:
  ray-head:
    <<: *node
    hostname: ray-head
    command: >-
      ray start --head --block --num-cpus=${HEAD_CPUS:-1}
      --port=6379 --dashboard-host=0.0.0.0 --dashboard-port=8265 --ray-client-server-port=10001
      --node-manager-port=6380 --object-manager-port=6381 --runtime-env-agent-port=6382
      --dashboard-agent-grpc-port=6383 --dashboard-agent-listen-port=52365 --metrics-export-port=6384
      --min-worker-port=10002 --max-worker-port=10999
    ports:
      - "127.0.0.1:8265:8265"         # dashboard and job submission (loopback only)
      - "127.0.0.1:10001:10001"       # Ray client
    healthcheck:
      test: ["CMD-SHELL", "ray health-check --address=ray-head:6379"]
      interval: 10s
      timeout: 10s
      retries: 12
      start_period: 30s

  ray-worker:
    <<: *node
    command: >-
      ray start --address=ray-head:6379 --block --num-cpus=${WORKER_CPUS:-2}
      --node-manager-port=6380 --object-manager-port=6381 --runtime-env-agent-port=6382
      --dashboard-agent-grpc-port=6383 --dashboard-agent-listen-port=52365 --metrics-export-port=6384
      --min-worker-port=10002 --max-worker-port=10999
    depends_on:
      ray-head:
        condition: service_healthy
    deploy:
      replicas: 2                     # or: docker compose up --scale ray-worker=N
    healthcheck:
      test: ["CMD-SHELL", "ray health-check --address=ray-head:6379 && pgrep -x raylet"]
      interval: 10s
      timeout: 10s
      retries: 12
      start_period: 30s

  submit-paper-figure:
    <<: *node
    restart: "no"                     # one shot: makes the dataset if missing, then the sweep
    depends_on:
      ray-head:
        condition: service_healthy
      ray-worker:
        condition: service_healthy
    command:
      - bash
      - -c
      - >-
        set -e;
        test -f /shared/offline_data/paper/metadata.json ||
        rllib-office submit --address http://ray-head:8265 -- dataset generate paper --out /shared/offline_data/paper;
        rllib-office submit --address http://ray-head:8265 -- sweep paper_figure --resume
        --out /shared/results/sweeps/paper_figure
        --set pretrain.run=/shared/results/pretrain_sac
        --set pretrain.overrides.pretrain.dataset=/shared/offline_data/paper;
        rllib-office report /shared/results/sweeps/paper_figure

volumes:
  shared:
