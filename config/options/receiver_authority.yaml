# Wire format option (mode:=config/options/receiver_authority.yaml): a received decision's authority is the
# receiver's own PageRank of its decider, not the one the decider claims (bound of selfish (d)).
authority: receiver
