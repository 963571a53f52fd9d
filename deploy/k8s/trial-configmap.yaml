# The trial: a copo.proto.TrialConfig in protobuf text format, as `copo train` resolves it
# (obs_dim: 91 for roundabout / intersection / bottleneck / parkinglot, 93 for tollgate;
# extra_dim as copo train writes it for the algorithm: 0 for ipo and copo).
#
#   workers       MUST equal the replicas of deployment copo-workers (or be less): each
#                 worker samples train_batch_env_steps / workers env steps per policy
#                 version, so with fewer live workers than this the batch never fills.
#   learner_port  fixed (5555 fragments, 5556 weights) so that the Service can name them.
#   out_dir       on the copo-results volume; a restarted learner resumes from it.
apiVersion: v1
kind: ConfigMap
metadata:
  name: copo-trial
  labels: {app.kubernetes.io/name: copo}
data:
  trial.txtpb: |
    env { scenario: "roundabout" }
    algorithm { name: "copo" seed: 0 threads: 2 }
    total_env_steps: 1000000
    train_batch_env_steps: 1024
    workers: 4
    checkpoint_every: 10
    out_dir: "/results/roundabout-copo-0"
    learner_address: "tcp://0.0.0.0"
    learner_port: 5555
    keys_dir: "/keys"
    obs_dim: 91
    extra_dim: 0
