# Joins the shards into OUT once every pod of rubsim-generate has
# succeeded. Created suspended; start it with
#   kubectl patch job rubsim-merge --type=merge -p '{"spec":{"suspend":false}}'
# It checks every shard before writing anything, so a missing or
# incomplete shard makes it fail naming it, never a wrong dataset.
apiVersion: batch/v1
kind: Job
metadata:
  name: rubsim-merge
spec:
  suspend: true
  backoffLimit: 2
  podReplacementPolicy: Failed
  template:
    spec:
      restartPolicy: Never
      securityContext:
        { runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, fsGroupChangePolicy: OnRootMismatch }
      containers:
        - name: merge
          image: rubsim
          envFrom:
            - configMapRef: { name: rubsim-dataset }
          command: ["/bin/sh", "-c"]
          args:
            - set --; i=0;
              while [ "$i" -lt "$SHARDS" ]; do set -- "$@" "$OUT-shards/shard-$i"; i=$((i + 1)); done;
              exec rubsim merge "$OUT" "$@"
          resources:
            limits: { cpu: "1", memory: 256Mi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: rubsim-data }
