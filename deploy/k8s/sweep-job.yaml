# A sweep (copo sweep): algorithms x scenarios x seeds, run inside one pod, each trial a
# `copo train` with its learner and workers on that pod's loopback (no keys needed), its
# results in out/<scenario>/<algorithm>/seed_<s>. Apply on its own:
#   kubectl apply -f deploy/k8s/sweep-job.yaml
#   kubectl logs -f job/copo-sweep
# The keys of the file are those of coordinator/sweep.h. Size the pod's CPUs to
# concurrent x (workers + learner_threads). A Job that is retried continues with --resume:
# finished trials are skipped, unfinished ones continue from their checkpoints.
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
    steps: 1000000
    concurrent: 2
    workers: 2
    batch_steps: 1024
    checkpoint_every: 10
    learner_threads: 1
    out: /results/sweeps/roundabout-ipo-vs-copo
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
          command: ["/bin/sh", "-c"]
          args:
            - |
              # The first run starts the grid; a retried pod continues it.
              resume=
              [ -d /results/sweeps/roundabout-ipo-vs-copo ] && resume=--resume
              exec copo sweep /etc/copo/sweep.yaml $resume
          resources:
            requests: {cpu: "6", memory: 6Gi}  # 2 trials x (2 workers + 1)
            limits: {memory: 12Gi}
          volumeMounts:
            - {name: sweep, mountPath: /etc/copo, readOnly: true}
            - {name: results, mountPath: /results}
      volumes:
        - name: sweep
          configMap: {name: copo-sweep}
        - name: results
          persistentVolumeClaim: {claimName: copo-sweep-results}
