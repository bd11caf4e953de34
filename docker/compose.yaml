# docker compose -f docker/compose.yaml up --build   (or podman-compose; docs/container.md)
# SUBFDC_PUBLISH_PORT picks the loopback port on the host (8080).
services:
  subfdc:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: subfdc:latest
    ports:
      - "127.0.0.1:${SUBFDC_PUBLISH_PORT:-8080}:8080"
    environment:
      SUBFDC_WORKERS: "2"
      SUBFDC_MAX_QUEUED_JOBS: "16"
      SUBFDC_MAX_STREAMS: "8"
    read_only: true
    tmpfs:
      - /tmp
    volumes:
      - subfdc-data:/var/lib/subfdc/data  # jobs survive restarts and new containers
    stop_signal: SIGTERM
    stop_grace_period: 20s
    restart: unless-stopped
volumes:
  subfdc-data:
