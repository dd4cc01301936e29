# One shard of a rubsim dataset per pod of a Kubernetes Indexed Job.
# Adapt the image, completions (= number of shards, also in --shard), the
# count and the volume, then: kubectl apply -f tools/k8s_generate.yaml
# When the job has completed, run once with the volume mounted:
#   rubsim merge /data/merged /data/shards/shard-*
# A retried pod resumes its shard (finished files are kept).
apiVersion: batch/v1
kind: Job
metadata:
  name: rubsim-generate
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: generate
          image: registry.example.com/rubsim:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - rubsim generate /scenarios/default.toml --count 10000 --jobs 4
              --shard "$JOB_COMPLETION_INDEX/16" --out "/data/shards/shard-$JOB_COMPLETION_INDEX"
          resources:
            requests: { cpu: "4", memory: "1Gi" }
          volumeMounts:
            - { name: data, mountPath: /data }
            - { name: scenarios, mountPath: /scenarios }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: rubsim-data }
        - name: scenarios
          configMap: { name: rubsim-scenarios }
