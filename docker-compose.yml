# A MongoDB replica set (official image), two anchor servers and a load balancer.
# Docker cannot run on the machines this project is developed on; this file is kept right
# by reading it (see README "Docker" and docs/scaling.md).
#   docker compose up --build     then   ws://localhost:9090/  and  http://localhost:9090/docs
#
#   mongo1, mongo2, mongo3   replica set rs0 (no arbiter: writes are acknowledged by a majority)
#   mongo-init               one-shot: rs.initiate once (deploy/mongo-init-replica-set.js)
#   server1, server2         the anchor server (Dockerfile), both on the same anchor space
#   lb                       nginx: WebSockets and HTTP on :9090 to server1/server2
#
# Only lb publishes a port. The members have no authentication and no TLS: keep them on
# this private network, or add --keyFile and users before exposing anything.

x-anchor-server: &anchor-server
  build: .
  restart: unless-stopped
  expose:
    - "9090"
  # The Dockerfile's HEALTHCHECK, with a longer start: the first start loads WordNet and
  # seeds the space.
  healthcheck:
    test: ["CMD", "python", "-c", "import urllib.request,sys; sys.exit(urllib.request.urlopen('http://127.0.0.1:9090/health').status != 200)"]
    interval: 10s
    timeout: 5s
    retries: 3
    start_period: 180s

x-anchor-environment: &anchor-environment
  # All three members: the driver finds the primary and follows it through elections.
  MONGODB_URI: mongodb://mongo1:27017,mongo2:27017,mongo3:27017/?replicaSet=rs0
  ANCHOR_DATABASE: anchor_space
  # Each process makes a unique process id of its own at start (host, pid, a random part;
  # it names the writer of a log entry and the holder of a partition lease), so nothing is
  # configured per replica. ANCHOR_PROCESS_ID would override it: never the same for two.
  # ROSBRIDGE_AUTH_TOKEN: change-me     # uncomment (on every server) to require a token

x-mongo-member: &mongo-member
  image: mongo:7.0
  restart: unless-stopped
  command: ["mongod", "--replSet", "rs0", "--bind_ip_all"]
  expose:
    - "27017"
  healthcheck:
    test: ["CMD", "mongosh", "--quiet", "--eval", "db.adminCommand('ping').ok"]
    interval: 5s
    timeout: 5s
    retries: 30

services:
  mongo1:
    <<: *mongo-member
    volumes:
      - mongo1-data:/data/db

  mongo2:
    <<: *mongo-member
    volumes:
      - mongo2-data:/data/db

  mongo3:
    <<: *mongo-member
    volumes:
      - mongo3-data:/data/db

  # Runs at every `up`; initiates the set the first time, then only waits for a primary.
  mongo-init:
    image: mongo:7.0
    restart: "no"
    depends_on:
      mongo1:
        condition: service_healthy
      mongo2:
        condition: service_healthy
      mongo3:
        condition: service_healthy
    volumes:
      - ./deploy/mongo-init-replica-set.js:/deploy/mongo-init-replica-set.js:ro
    entrypoint: ["mongosh", "--quiet", "mongodb://mongo1:27017/?directConnection=true", "/deploy/mongo-init-replica-set.js"]

  # The one server that seeds: an empty database gets the 6830-anchor grocery space.
  server1:
    <<: *anchor-server
    depends_on:
      mongo-init:
        condition: service_completed_successfully
    environment:
      <<: *anchor-environment
      ANCHOR_SEED_ANCHORS: "6830"

  # Every other server seeds nothing (ANCHOR_SEED_ANCHORS=0) and starts once server1 is
  # healthy, i.e. after the seeding: one seeding, whatever the start order. More servers:
  # copy this service (server3, ...) and add it to deploy/nginx.conf.
  server2:
    <<: *anchor-server
    depends_on:
      mongo-init:
        condition: service_completed_successfully
      server1:
        condition: service_healthy
    environment:
      <<: *anchor-environment
      ANCHOR_SEED_ANCHORS: "0"

  lb:
    image: nginx:1.28
    restart: unless-stopped
    depends_on:
      server1:
        condition: service_healthy
      server2:
        condition: service_healthy
    volumes:
      - ./deploy/nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "9090:9090"

volumes:
  mongo1-data:
  mongo2-data:
  mongo3-data:
