# One render spread over a Kubernetes indexed Job: pod N renders shard N of 4 into
# /render/parts/part-N.exr on a shared volume, then (once the Job is complete) the merge Job below
# adds the parts:
#   kubectl apply -f k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete job/caustic-render --timeout=24h
#   kubectl apply -f k8s-merge-job.yaml
# The image `caustic:latest` is one you build holding the `caustic` binary; the PersistentVolumeClaim
# `caustic-render` (ReadWriteMany) holds the scene as /render/scene.ron and receives the parts.
# A pod that fails is started again (backoffLimitPerIndex) and continues from its checkpoint.
# Keep `completions`, `parallelism` and SHARDS equal.
apiVersion: batch/v1
kind: Job
metadata:
  name: caustic-render
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: caustic
          image: caustic:latest
          env:
            - name: SHARDS
              value: "4"
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              i=$JOB_COMPLETION_INDEX
              mkdir -p /render/parts
              resume=""
              if [ -f /render/parts/part-$i.ckpt ]; then resume=--resume; fi
              exec caustic render /render/scene.ron --integrator pt --spp 256 --seed 7 \
                --shard "$i/$SHARDS" --threads 1 --snapshot-every 300 --quiet $resume \
                -o /render/parts/part-$i.exr
          resources:
            requests: {cpu: "1"}
            limits: {cpu: "1"}
          volumeMounts:
            - {name: render, mountPath: /render}
      volumes:
        - name: render
          persistentVolumeClaim: {claimName: caustic-render}
