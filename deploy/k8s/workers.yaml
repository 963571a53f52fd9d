# Rollout workers: scale with replicas, and keep the trial's `workers` equal to it (see
# trial-configmap.yaml). Each worker's --index only seeds its random streams (and names
# it in the learner's log); it comes from COPO_WORKER_INDEX when set, else from a hash of
# the pod name, so that replicas of one Deployment sample different episodes. Two equal
# indices would only mean two workers sampling the same episodes.
# Workers connect to the Service; one that hears nothing from the learner for 120 s exits
# (3) and is restarted, so start order does not matter. A worker exits 0 on the learner's
# STOP, which the learner sends at the end of the trial and also when it is terminated
# (pod deleted or evicted): the container is restarted and joins the next learner. When
# the learner logs "trial finished", delete this Deployment (or scale it to 0).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: copo-workers
  labels: {app.kubernetes.io/name: copo, app.kubernetes.io/component: worker}
spec:
  replicas: 4
  selector:
    matchLabels: {app.kubernetes.io/name: copo, app.kubernetes.io/component: worker}
  template:
    metadata:
      labels: {app.kubernetes.io/name: copo, app.kubernetes.io/component: worker}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}
      containers:
        - name: worker
          image: copo:0.1
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - |
              index=${COPO_WORKER_INDEX:-$(( $(printf %s "$POD_NAME" | cksum | cut -d' ' -f1) % 1000000 ))}
              echo "pod $POD_NAME: worker index $index"
              exec copo-worker --trial /etc/copo/trial.txtpb \
                --fragments tcp://copo-learner:5555 --weights tcp://copo-learner:5556 \
                --index "$index" --keys /keys
          env:
            - name: POD_NAME
              valueFrom: {fieldRef: {fieldPath: metadata.name}}
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {memory: 2Gi}
          volumeMounts:
            - {name: trial, mountPath: /etc/copo, readOnly: true}
            - {name: keys, mountPath: /keys, readOnly: true}
      volumes:
        - name: trial
          configMap: {name: copo-trial}
        - name: keys
          secret:
            secretName: copo-worker-keys
            defaultMode: 0440
            items:
              - {key: worker.key, path: worker.key}
              - {key: worker.pub, path: worker.pub}
              - {key: learner.pub, path: learner.pub}
