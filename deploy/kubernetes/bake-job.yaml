# The shard bakes of `caustica bake-all LIBRARY --emit-jobs /work/jobs` as one Indexed Job: pod k
# runs line k + 1 of bake.tasks (JOB_COMPLETION_INDEX is 0-based). Set `completions` to the line
# count of bake.tasks (submit.sh prints it); `parallelism` to the pods you want at once.
# The scenes, meshes, outputs and the jobs folder live on the shared volume `caustica-work`
# (a ReadWriteMany PersistentVolumeClaim), at the same paths bake-all saw when it wrote the tasks.
# Not run here: this project has no Kubernetes cluster to test it on (deploy/kubernetes/README.md).
apiVersion: batch/v1
kind: Job
metadata:
  name: caustica-bake
spec:
  completionMode: Indexed
  completions: 4          # = wc -l < /work/jobs/bake.tasks
  parallelism: 4
  backoffLimitPerIndex: 2 # Kubernetes >= 1.28; a retried shard continues its partial file (--resume)
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: bake
          image: caustica:latest   # deploy/kubernetes/Dockerfile
          command: ["bash", "-c"]
          args:
            - |
              set -euo pipefail
              line=$(sed -n "$((JOB_COMPLETION_INDEX + 1))p" /work/jobs/bake.tasks)
              eval "exec caustica $line"
          resources:
            requests: {cpu: "4", memory: 4Gi}
          volumeMounts:
            - {name: work, mountPath: /work}
      volumes:
        - name: work
          persistentVolumeClaim: {claimName: caustica-work}
