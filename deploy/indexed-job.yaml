# graspd batch sharded over a Kubernetes Indexed Job: pod k runs the items whose index is
# k modulo 4 (graspd reads JOB_COMPLETION_INDEX and JOB_COMPLETIONS, which an Indexed
# Job sets) and writes /results/shard-<k>.ndjson. The union of the four files, sorted
# by "index", is what one `graspd batch` of the whole manifest writes.
# tests/api/cli.rs runs this pod's command four times locally with those variables set.
apiVersion: v1
kind: ConfigMap
metadata:
  name: graspd-batch-manifest
data:
  job.yaml: |
    objects: [builtin:can, builtin:box, builtin:mug]
    hands: [builtin:robotiq-2f-85, builtin:franka-hand]
    loads:
      - {mass: 0.2}
      - {mass: 0.4}
    search: {candidates: 500, seed: 1, top_k: 3}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: graspd-batch
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: graspd
          image: graspd:latest
          command: ["graspd", "batch", "/manifest/job.yaml", "--resume",
                    "--out", "/results/shard-$(JOB_COMPLETION_INDEX).ndjson"]
          env:
            - name: JOB_COMPLETIONS
              value: "4"
          volumeMounts:
            - {name: manifest, mountPath: /manifest}
            - {name: results, mountPath: /results}
      volumes:
        - name: manifest
          configMap: {name: graspd-batch-manifest}
        - name: results
          persistentVolumeClaim: {claimName: graspd-batch-results}
