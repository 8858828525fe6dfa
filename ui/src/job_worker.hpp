#pragma once
// A console job started on a worker thread (the check dialogs): job->start() there, no exception
// across the thread (one becomes an I/O error, after `on_throw`, e.g. the arm's stop), and the
// outcome handed to `done` on `context`'s thread, queued.
#include <QMetaObject>
#include <QObject>
#include <exception>
#include <memory>
#include <thread>

#include "sabci/common/result.hpp"

namespace sabci::ui {

template <class Outcome, class Job, class Done, class OnThrow = void (*)(Job&)>
std::thread startOnWorker(QObject* context, std::shared_ptr<Job> job, Done done, OnThrow on_throw = [](Job&) {}) {
  return std::thread([context, job, done, on_throw] {
    Result<Outcome> r = makeError(ErrorCode::kAborted, "not run");
    try {
      r = job->start();
    } catch (const std::exception& e) {  // no exception crosses the thread
      on_throw(*job);
      r = makeError(ErrorCode::kIo, e.what());
    }
    QMetaObject::invokeMethod(context, [done, r] { done(r); }, Qt::QueuedConnection);
  });
}

}  // namespace sabci::ui
