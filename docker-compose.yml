# Two graspd replicas sharing PostgreSQL (the job queue) and MinIO (an S3-compatible
# store), for trying "More than one machine" (README) on one host:
#
#   docker compose up --build
#   curl localhost:8081/readyz; curl localhost:8082/readyz
#
# tests/api/cli.rs checks that the graspd services' image, ports, probes and variable
# names match what the binary reads. (No Docker engine runs on the development machine;
# tests/replicas/run.sh runs the same set-up there without containers.)
x-graspd: &graspd
  build: .
  image: graspd:latest
  command: ["serve"]
  environment: &graspd-env
    GRASPD_ADDR: 0.0.0.0:8080
    GRASPD_STORE: s3://graspd/compose
    GRASPD_QUEUE: postgres://graspd:graspd@postgres:5432/graspd
    GRASPD_JSON_LOGS: "true"
    AWS_ENDPOINT: http://minio:9000
    AWS_ALLOW_HTTP: "true"
    AWS_REGION: us-east-1
    AWS_ACCESS_KEY_ID: graspd
    AWS_SECRET_ACCESS_KEY: graspd-secret
  healthcheck:
    test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/readyz"]
    interval: 5s
    timeout: 2s
    retries: 3
  depends_on:
    postgres: {condition: service_healthy}
    bucket: {condition: service_completed_successfully}

services:
  graspd-a:
    <<: *graspd
    environment:
      <<: *graspd-env
      GRASPD_REPLICA: graspd-a
    ports: ["8081:8080"]
  graspd-b:
    <<: *graspd
    environment:
      <<: *graspd-env
      GRASPD_REPLICA: graspd-b
    ports: ["8082:8080"]
  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: graspd
      POSTGRES_PASSWORD: graspd
      POSTGRES_DB: graspd
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "graspd"]
      interval: 2s
      retries: 15
    volumes: [postgres:/var/lib/postgresql/data]
  minio:
    image: minio/minio:RELEASE.2025-04-22T22-12-26Z
    command: ["server", "/data"]
    environment:
      MINIO_ROOT_USER: graspd
      MINIO_ROOT_PASSWORD: graspd-secret
    volumes: [minio:/data]
  # Creates the bucket once MinIO answers.
  bucket:
    image: minio/mc:RELEASE.2025-04-16T18-13-26Z
    depends_on: [minio]
    entrypoint: ["/bin/sh", "-c"]
    command:
      - until mc alias set m http://minio:9000 graspd graspd-secret; do sleep 1; done && mc mb -p m/graspd

volumes:
  postgres: {}
  minio: {}
