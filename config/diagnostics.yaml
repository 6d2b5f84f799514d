# Every node's /diagnostics status (swarm_runtime.diagnostics), loaded at /scenario/diagnostics by
# launch/scenario.launch (and the batch runner's parameter tree).
period: 5.0            # sim s between two statuses of one node; 0 = no diagnostics
contact_timeout: 5.0   # sim s: ERROR when a node that listens to other agents heard none for this
                       # long (the thesis's contact timeout, trust.yaml's external_contact_timeout)
