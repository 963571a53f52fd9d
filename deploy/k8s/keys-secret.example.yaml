# CURVE keys, as two Secrets so that worker pods never hold the learner's secret key.
# Do not fill in this file by hand and do not commit real keys: make them with copo keygen
# and create the Secrets straight from its output:
#
#   copo keygen --out keys
#   kubectl create secret generic copo-learner-keys \
#     --from-file=learner.key=keys/learner.key --from-file=learner.pub=keys/learner.pub \
#     --from-file=authorized-worker.pub=keys/authorized/worker.pub
#   kubectl create secret generic copo-worker-keys \
#     --from-file=worker.key=keys/worker.key --from-file=worker.pub=keys/worker.pub \
#     --from-file=learner.pub=keys/learner.pub
#
# (Secret keys cannot hold a '/', so authorized/worker.pub travels as authorized-worker.pub
# and the learner's volume puts it back at /keys/authorized/worker.pub.)
# This file only shows the shape (kustomization.yaml leaves it out so that applying the
# folder never replaces real keys); applied as it is, its placeholders make the learner
# stop at once with "... does not hold exactly one 40-character Z85 CURVE key".
apiVersion: v1
kind: Secret
metadata:
  name: copo-learner-keys
  labels: {app.kubernetes.io/name: copo}
type: Opaque
stringData:
  learner.key: "REPLACE: keys/learner.key from copo keygen"
  learner.pub: "REPLACE: keys/learner.pub"
  authorized-worker.pub: "REPLACE: keys/authorized/worker.pub"
---
apiVersion: v1
kind: Secret
metadata:
  name: copo-worker-keys
  labels: {app.kubernetes.io/name: copo}
type: Opaque
stringData:
  worker.key: "REPLACE: keys/worker.key"
  worker.pub: "REPLACE: keys/worker.pub"
  learner.pub: "REPLACE: keys/learner.pub"
