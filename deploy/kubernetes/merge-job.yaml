# The merges (one per asset, lines of merge.tasks) once every shard of caustica-bake succeeded.
# Kubernetes has no dependency between Jobs: apply this after `kubectl wait --for=condition=complete
# job/caustica-bake` (deploy/kubernetes/README.md), or from a workflow engine (Argo, Tekton).
# Not run here: this project has no Kubernetes cluster to test it on.
apiVersion: batch/v1
kind: Job
metadata:
  name: caustica-merge
spec:
  completionMode: Indexed
  completions: 1          # = wc -l < /work/jobs/merge.tasks
  parallelism: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: caustica:latest
          command: ["bash", "-c"]
          args:
            - |
              set -euo pipefail
              line=$(sed -n "$((JOB_COMPLETION_INDEX + 1))p" /work/jobs/merge.tasks)
              eval "exec caustica $line"
          resources:
            requests: {cpu: "1", memory: 2Gi}
          volumeMounts:
            - {name: work, mountPath: /work}
      volumes:
        - name: work
          persistentVolumeClaim: {claimName: caustica-work}
