# A Monte-Carlo set (or sweep) over a Kubernetes cluster: an Indexed Job with N completions runs
# `formsim run --shard $JOB_COMPLETION_INDEX/N`, each pod into its own folder of one shared volume;
# `formsim merge` then gives the table one run on one machine gives (same per-seed hashes).
#
#   docker/build-images.sh                    # formsim:latest (push it where the cluster pulls from)
#   kubectl apply -f cluster/kubernetes-indexed-job.yaml
#   kubectl wait --for=condition=complete job/formsim-monte-carlo --timeout=1h
#   kubectl run merge --rm -i --image=formsim:latest --overrides='…same volume…' -- \
#       formsim merge /out/shard-0 /out/shard-1 /out/shard-2 /out/shard-3 --out /out/all
#
# Keep completions, parallelism and the N of --shard equal; each shard uses --jobs threads.
apiVersion: batch/v1
kind: Job
metadata:
  name: formsim-monte-carlo
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: formsim
          image: formsim:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              formsim run /usr/local/share/formsim/scenarios/mekf-fast-variable-q.toml --inprocess --no-plots
              --monte-carlo 64 --sweep vehicle.1.estimator.process_noise=variable,constant
              --shard "$JOB_COMPLETION_INDEX/4" --jobs 2
              --out "/out/shard-$JOB_COMPLETION_INDEX"
          resources:
            requests: {cpu: "2", memory: 256Mi}
            limits: {cpu: "2", memory: 512Mi}
          volumeMounts:
            - {name: out, mountPath: /out}
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: formsim-out  # a ReadWriteMany claim, e.g. NFS
