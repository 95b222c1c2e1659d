# docker compose up --build   ->  BondStudio at http://127.0.0.1:8000
#
# The stack: the app (BONDSTUDIO_WORKERS server processes sharing the port), PostgreSQL (the
# store and the broker between the workers: LISTEN/NOTIFY), and a Dask scheduler with its
# workers (parameter studies). Only the app's port is published, on the host's loopback.
# tests/test_compose.py runs this same topology as processes (Docker is not needed for it).
# For a shared host set BONDSTUDIO_DB_PASSWORD (the database is reached only inside the stack).

# One image for the app and the Dask processes, built here (never pulled: a study's runs import
# bondstudio, so the workers need this code).
x-image: &image
  build:
    context: .
    dockerfile: Dockerfile
  image: bondstudio:latest
  pull_policy: build

services:
  bondstudio:
    <<: *image
    ports:
      - "127.0.0.1:8000:8000"   # loopback only; write "8000:8000" to serve the network
    volumes:
      - bondstudio-data:/data   # the data folder (the store itself is PostgreSQL's)
    environment:
      BONDSTUDIO_DATA: /data
      BONDSTUDIO_TIME_BUDGET: "10"
      BONDSTUDIO_WORKERS: "2"
      BONDSTUDIO_DATABASE_URL: postgresql://bondstudio:${BONDSTUDIO_DB_PASSWORD:-bondstudio}@postgres:5432/bondstudio
      BONDSTUDIO_DASK_SCHEDULER: tcp://dask-scheduler:8786
    depends_on:
      postgres:
        condition: service_healthy
      dask-scheduler:
        condition: service_started
    restart: unless-stopped

  postgres:
    image: postgres:16-bookworm
    environment:
      POSTGRES_USER: bondstudio
      POSTGRES_PASSWORD: ${BONDSTUDIO_DB_PASSWORD:-bondstudio}
      POSTGRES_DB: bondstudio
    volumes:
      - bondstudio-db:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "bondstudio", "-d", "bondstudio"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped

  dask-scheduler:
    <<: *image
    command: ["dask", "scheduler", "--host", "0.0.0.0", "--port", "8786", "--no-dashboard"]
    healthcheck:
      disable: true   # the image's own check asks the app's port
    restart: unless-stopped

  dask-worker:
    <<: *image
    command:
      - dask
      - worker
      - tcp://dask-scheduler:8786
      - --nworkers
      - "1"
      - --nthreads
      - "1"
      - --no-dashboard
      - --local-directory
      - /tmp/dask   # the image's user writes only there and in /data
    healthcheck:
      disable: true
    deploy:
      replicas: 2
    depends_on:
      - dask-scheduler
    restart: unless-stopped

volumes:
  bondstudio-data:
  bondstudio-db:
