# kubectl apply -k deploy/k8s : one trial across pods. The key Secrets are created with
# kubectl (keys-secret.example.yaml says how) and the sweep Job is applied on its own, so
# neither is listed here.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - trial-configmap.yaml
  - results-pvc.yaml
  - learner.yaml
  - workers.yaml
