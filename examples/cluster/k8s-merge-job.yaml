# The merge step of k8s-indexed-job.yaml, applied once that Job is complete: writes
# /render/image.exr, byte for byte the single-process render, or fails naming the missing,
# duplicated or foreign part.
apiVersion: batch/v1
kind: Job
metadata:
  name: caustic-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: caustic:latest
          command: ["caustic", "merge", "/render/parts/", "-o", "/render/image.exr"]
          volumeMounts:
            - {name: render, mountPath: /render}
      volumes:
        - name: render
          persistentVolumeClaim: {claimName: caustic-render}
