# rllib-office on the official Ray 2.60 CPU image for Python 3.11: one image for the head, the
# workers and the one-shot submitter (docker/docker-compose.yml). Build from the repository root:
#   docker build -f docker/Dockerfile -t rllib-office:latest .
FROM rayproject/ray:2.60.0-py311-cpu

WORKDIR /home/ray/rllib-office
# The dependencies first (a layer that survives code changes); torch's CPU wheel, never CUDA.
COPY --chown=ray:users pyproject.toml README.md ./
RUN python - <<'PY' > /tmp/requirements.txt
import tomllib
print("\n".join(tomllib.load(open("pyproject.toml", "rb"))["project"]["dependencies"]))
PY
RUN pip install --no-cache-dir --extra-index-url https://download.pytorch.org/whl/cpu -r /tmp/requirements.txt
# The package itself, so `rllib-office submit` works in the submitter; jobs still run the code they
# carry (`runtime_env.working_dir`), not this copy.
COPY --chown=ray:users rllib_office ./rllib_office
COPY --chown=ray:users tune_configs ./tune_configs
COPY --chown=ray:users scripts ./scripts
RUN pip install --no-cache-dir --no-deps -e .
# Results and datasets live on storage every node mounts at the same path (Tune needs one path).
ENV RLLIB_OFFICE_SHARED=/shared RAY_USAGE_STATS_ENABLED=0 RAY_DEDUP_LOGS=1
