# One shard of the dataset per pod of an Indexed Job: pod i writes shard
# i of SHARDS into OUT-shards/shard-i on the shared volume. Settings come
# from the rubsim-dataset ConfigMap of kustomization.yaml: apply with
# `kubectl apply -k tools/k8s`, not this file alone. A retried pod resumes
# its shard (finished files are kept).
apiVersion: batch/v1
kind: Job
metadata:
  name: rubsim-generate
spec:
  completionMode: Indexed
  completions: 1 # set from SHARDS by kustomization.yaml
  parallelism: 1 # likewise
  # Per-index retries (Kubernetes ≥ 1.29): a shard that keeps failing does
  # not use up the retries of the others.
  backoffLimitPerIndex: 3
  # A replacement pod only once the old one has stopped: never two writers
  # in one shard folder (rubsim would refuse the second, see its lock).
  podReplacementPolicy: Failed
  template:
    spec:
      restartPolicy: Never
      securityContext:
        { runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, fsGroupChangePolicy: OnRootMismatch }
      containers:
        - name: generate
          image: rubsim
          envFrom:
            - configMapRef: { name: rubsim-dataset }
          env:
            - name: CPUS # worker threads = the CPU limit below, rounded up
              valueFrom:
                resourceFieldRef: { resource: limits.cpu, divisor: "1" }
          command: ["/bin/sh", "-c"]
          args:
            - exec rubsim generate "$SCENARIO" --count "$COUNT"
              --shard "$JOB_COMPLETION_INDEX/$SHARDS" --jobs "$CPUS"
              --split-by "$SPLIT_BY" --split-ratios "$SPLIT_RATIOS"
              --out "$OUT-shards/shard-$JOB_COMPLETION_INDEX"
          resources:
            # Requests default to the limits. About 65 MB at one worker
            # thread and 40 MB more per further one (default scenario).
            limits: { cpu: "4", memory: 512Mi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: rubsim-data }
