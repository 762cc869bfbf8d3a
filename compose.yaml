# TactEx platform: a Zenoh router, one container per service, the gateway.
# Validate with `docker-compose -f compose.yaml config -q` (CI does). Running it needs a Docker engine.
x-tactex-service: &tactex-service
  build: .
  image: tactex:0.1.0
  restart: unless-stopped
  environment: &tactex-env
    TACTEX_ROBOT_ID: ${TACTEX_ROBOT_ID:-rig0}
    TACTEX_ZENOH_CONNECT: tcp/router:7447
    TACTEX_LOG_FORMAT: json
  depends_on:
    router:
      condition: service_healthy

services:
  router:
    image: eclipse/zenoh:1.10.2
    restart: unless-stopped
    # Explicit endpoint, no multicast scouting; the REST plugin only serves the health check.
    command: ["-l", "tcp/0.0.0.0:7447", "--no-multicast-scouting", "--rest-http-port", "8000"]
    ports:
      - "7447:7447"
    healthcheck:
      test: ["CMD-SHELL", "wget -q -O - http://localhost:8000/@/local/router >/dev/null || exit 1"]
      interval: 5s
      timeout: 3s
      retries: 10

  rig:
    <<: *tactex-service
    command: ["python", "-m", "sim_rig"]
    environment:
      <<: *tactex-env
      TACTEX_RIG_SCENE: fruit_market
      TACTEX_RIG_MODE: realtime
    healthcheck:
      test: ["CMD", "tactex", "health-check", "rig"]
      interval: 5s
      timeout: 5s
      retries: 10

  task_rig:  # the MULSA task rig: answers rig.arm.move like `rig`, so run one or the other
    <<: *tactex-service
    profiles: ["mulsa"]
    command: ["python", "-m", "sim_rig.tasks"]
    environment:
      <<: *tactex-env
      TACTEX_TASK_RIG_TASK: packing
    healthcheck:
      test: ["CMD", "tactex", "health-check", "task_rig"]
      interval: 5s
      timeout: 5s
      retries: 10

  mulsa:  # the MULSA policy closed loop (with task_rig, or a real arm and sensors)
    <<: *tactex-service
    profiles: ["mulsa"]
    command: ["python", "-m", "services.mulsa"]
    environment:
      <<: *tactex-env
      TACTEX_MULSA_MODEL_DIR: /app/services/mulsa/models/mulsa-packing-cpu
    depends_on:
      router: {condition: service_healthy}
      arm: {condition: service_healthy}
      sensors: {condition: service_healthy}
    healthcheck:
      test: ["CMD", "tactex", "health-check", "mulsa"]
      interval: 5s
      timeout: 5s
      retries: 20

  sensors:
    <<: *tactex-service
    command: ["python", "-m", "services.sensors"]
    environment:
      <<: *tactex-env
      TACTEX_SENSORS_CALIBRATION_DIR: /app/var/calibration
    volumes:
      - calibration:/app/var/calibration
    healthcheck:
      test: ["CMD", "tactex", "health-check", "sensors"]
      interval: 5s
      timeout: 5s
      retries: 10

  tactile:
    <<: *tactex-service
    command: ["python", "-m", "services.tactile"]
    healthcheck:
      test: ["CMD", "tactex", "health-check", "tactile"]
      interval: 5s
      timeout: 5s
      retries: 10

  arm:
    <<: *tactex-service
    command: ["python", "-m", "services.arm"]
    environment:
      <<: *tactex-env
      TACTEX_ARM_BACKEND: sim  # xarm with TACTEX_ARM_XARM_IP for the real uFactory 850
    healthcheck:
      test: ["CMD", "tactex", "health-check", "arm"]
      interval: 5s
      timeout: 5s
      retries: 10

  llm:
    <<: *tactex-service
    command: ["python", "-m", "services.llm"]
    environment:
      <<: *tactex-env
      TACTEX_LLM_BACKEND: rules  # openai with TACTEX_LLM_ENDPOINT (and _MODEL, _API_KEY) for an LLM
    healthcheck:
      test: ["CMD", "tactex", "health-check", "llm"]
      interval: 5s
      timeout: 5s
      retries: 10

  segmentation:
    <<: *tactex-service
    command: ["python", "-m", "services.segmentation"]
    environment:
      <<: *tactex-env
      TACTEX_SEGMENTATION_BACKEND: dense  # the shipped rig-trained model; see services/segmentation/README.md
    healthcheck:
      test: ["CMD", "tactex", "health-check", "segmentation"]
      interval: 5s
      timeout: 5s
      retries: 10

  orchestrator:
    <<: *tactex-service
    command: ["python", "-m", "services.orchestrator"]
    environment:
      <<: *tactex-env
      TACTEX_ORCHESTRATOR_STORE_PATH: /app/var/orchestrator/jobs.sqlite3
    volumes:
      - orchestrator-jobs:/app/var/orchestrator
    healthcheck:
      test: ["CMD", "tactex", "health-check", "orchestrator"]
      interval: 5s
      timeout: 5s
      retries: 10

  safety:
    <<: *tactex-service
    command: ["python", "-m", "services.safety"]
    environment:
      <<: *tactex-env
      TACTEX_SAFETY_MAX_FORCE_N: "30"
    healthcheck:
      test: ["CMD", "tactex", "health-check", "safety"]
      interval: 5s
      timeout: 5s
      retries: 10

  gateway:
    <<: *tactex-service
    command: ["python", "-m", "gateway"]
    environment:
      <<: *tactex-env
      TACTEX_GATEWAY_HOST: 0.0.0.0
      TACTEX_GATEWAY_PORT: "8000"
      TACTEX_GATEWAY_EXPECTED_SERVICES: rig,sensors,tactile,arm,llm,segmentation,orchestrator,safety
    ports:
      - "8000:8000"
    depends_on:
      router:
        condition: service_healthy
      orchestrator:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "tactex", "health-check", "gateway"]
      interval: 5s
      timeout: 5s
      retries: 10

volumes:
  orchestrator-jobs:
  calibration:
