// Initiates the replica set rs0 of docker-compose.yml (mongo1, mongo2, mongo3) once.
//
// Run by the one-shot service `mongo-init` against mongo1:
//   mongosh --quiet "mongodb://mongo1:27017/?directConnection=true" /deploy/mongo-init-replica-set.js
// Idempotent: when the set already has a configuration (every later `docker compose up`),
// it changes nothing. Exits 0 once the set has a primary, 1 if none is elected in time,
// so the servers (which wait for this service to complete) start against a writable set.

const SET = "rs0";
const MEMBERS = [
  // mongo1 is preferred as primary (priority 2) so that the primary is predictable after
  // a full restart; any member can be elected when it is down.
  { _id: 0, host: "mongo1:27017", priority: 2 },
  { _id: 1, host: "mongo2:27017", priority: 1 },
  { _id: 2, host: "mongo3:27017", priority: 1 },
];
const NOT_YET_INITIALIZED = 94; // replSetGetStatus before rs.initiate

function replicaSetStatus() {
  try {
    return db.adminCommand({ replSetGetStatus: 1 });
  } catch (e) {
    if (e.code === NOT_YET_INITIALIZED) {
      return null;
    }
    throw e;
  }
}

let status = replicaSetStatus();
if (status === null || status.code === NOT_YET_INITIALIZED) {
  print(`initiating replica set ${SET} with ${MEMBERS.map((m) => m.host).join(", ")}`);
  rs.initiate({ _id: SET, members: MEMBERS });
} else {
  print(`replica set ${status.set} already initiated (${status.members.length} members)`);
}

for (let waited = 0; waited < 120; waited++) {
  status = replicaSetStatus();
  const primary = status && status.members && status.members.find((m) => m.stateStr === "PRIMARY");
  if (primary) {
    print(`replica set ${SET}: primary ${primary.name}`);
    quit(0);
  }
  sleep(1000);
}
print(`replica set ${SET}: no primary after 120 s`);
quit(1);
