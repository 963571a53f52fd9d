# A sweep (copo sweep): algorithms x scenarios x seeds, run inside one pod, each trial's
# learner and workers on that pod's loopback (no keys needed). Apply on its own:
#   kubectl apply -f deploy/k8s/sweep-job.yaml
#   kubectl logs -f job/copo-sweep
# The experiment file is a copo.proto.ExperimentConfig in YAML, keys named as the proto's
# fields; base holds TrialConfig settings shared by every trial. Size the pod's CPUs to
# concurrent_trials x (workers + the learner's threads).
apiVersion: v1
kind: ConfigMap
metadata:
  name: copo-sweep
  labels: {app.kubernetes.io/name: copo, app.kubernetes.io/component: sweep}
data:
  sweep.yaml: |
    name: roundabout-ipo-vs-copo
    algorithms: [ipo, copo]
    scenarios: [roundabout]
    seeds: [0, 1, 2]
    total_env_steps: 1000000
    concurrent_trials: 2
    workers: 2
    out_dir: /results/sweeps/roundabout-ipo-vs-copo
    base:
      train_batch_env_steps: 1024
      checkpoint_every: 10
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: copo-sweep-results
  labels: {app.kubernetes.io/name: copo, app.kubernetes.io/component: sweep}
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: copo-sweep
  labels: {app.kubernetes.io/name: copo, app.kubernetes.io/component: sweep}
spec:
  backoffLimit: 2
  template:
    metadata:
      labels: {app.kubernetes.io/name: copo, app.kubernetes.io/component: sweep}
    spec:
      restartPolicy: Never
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}
      containers:
        - name: sweep
          image: copo:0.1
          imagePullPolicy: IfNotPresent
          command: ["copo", "sweep", "/etc/copo/sweep.yaml"]
          resources:
            requests: {cpu: "6", memory: 6Gi}
            limits: {memory: 12Gi}
          volumeMounts:
            - {name: sweep, mountPath: /etc/copo, readOnly: true}
            - {name: results, mountPath: /results}
      volumes:
        - name: sweep
          configMap: {name: copo-sweep}
        - name: results
          persistentVolumeClaim: {claimName: copo-sweep-results}
