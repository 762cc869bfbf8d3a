# One image for every TactEx service; compose.yaml picks the module each container runs.
FROM python:3.11-slim

ENV PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    MUJOCO_GL=egl \
    TACTEX_LOG_FORMAT=json

# EGL/GL for MuJoCo's offscreen rendering and OpenCV's runtime libraries.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libegl1 libgl1 libgles2 libglib2.0-0 \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /app
COPY pyproject.toml constraints.txt README.md ./
COPY schemas ./schemas
COPY services ./services
COPY gateway ./gateway
COPY sim_rig ./sim_rig
RUN pip install -c constraints.txt .

# The job store's volume mounts here; it must exist and belong to the service user before Docker
# creates the named volume from it.
RUN useradd --create-home tactex && mkdir -p /app/var/orchestrator /app/var/calibration /app/var/log && chown -R tactex /app/var
USER tactex
CMD ["tactex", "--help"]
