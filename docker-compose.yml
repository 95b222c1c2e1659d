# docker compose up --build   ->  BondStudio at http://127.0.0.1:8000
services:
  bondstudio:
    build:
      context: .
      dockerfile: Dockerfile
    image: bondstudio:latest
    ports:
      - "127.0.0.1:8000:8000"   # loopback only; write "8000:8000" to serve the network
    volumes:
      - bondstudio-data:/data   # the saved-models database (SQLite, WAL)
    environment:
      BONDSTUDIO_DATA: /data
      BONDSTUDIO_TIME_BUDGET: "10"
    restart: unless-stopped

volumes:
  bondstudio-data:
