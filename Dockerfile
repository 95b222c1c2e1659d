# BondStudio in one container: a Node stage builds the editor, a Python stage serves it all.

# --- editor --------------------------------------------------------------------------------
FROM node:20-bookworm-slim AS frontend
WORKDIR /src/frontend
COPY frontend/ ./
# No editor yet (or no package.json): ship an empty dist, the server then shows its plain page.
RUN if [ -f package.json ]; then \
      if [ -f package-lock.json ]; then npm ci --no-audit --no-fund; else npm install --no-audit --no-fund; fi \
      && npm run build; \
    else mkdir -p dist; fi

# --- server --------------------------------------------------------------------------------
FROM python:3.11-slim-bookworm AS server
ENV PYTHONDONTWRITEBYTECODE=1 PYTHONUNBUFFERED=1 PIP_NO_CACHE_DIR=1 \
    BONDSTUDIO_DATA=/data \
    BONDSTUDIO_MODELS=/app/models \
    BONDSTUDIO_FRONTEND=/app/frontend/dist
WORKDIR /app
COPY README.md /app/README.md
COPY backend/ /app/backend/
# the study extra: dask[distributed], for the app and the Dask scheduler and workers of docker-compose.yml
# (gcc builds the C library of LSODA stepped from C, backend/setup.py, and leaves with its cache)
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends gcc libc6-dev \
    && pip install --disable-pip-version-check "/app/backend[study]" \
    && apt-get purge -y -qq gcc libc6-dev && apt-get autoremove -y -qq && rm -rf /var/lib/apt/lists/*
COPY models/ /app/models/
COPY --from=frontend /src/frontend/dist/ /app/frontend/dist/
RUN useradd --system --uid 10001 --home-dir /data bondstudio && mkdir -p /data && chown bondstudio /data
USER bondstudio
VOLUME ["/data"]
EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s \
  CMD python -c "import urllib.request,sys; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=4).status == 200 else 1)"
# Inside the container the server must listen on all interfaces; docker-compose.yml publishes
# the port on the host's loopback only.
CMD ["bondstudio", "serve", "--host", "0.0.0.0", "--port", "8000", "--data", "/data"]
