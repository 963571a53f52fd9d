# The learner's results folder (progress.csv, result.json, checkpoints/): it outlives the
# pod, so a rescheduled learner resumes from its last checkpoint.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: copo-results
  labels: {app.kubernetes.io/name: copo}
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 5Gi
